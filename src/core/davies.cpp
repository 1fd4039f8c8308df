#include "davies.hpp"

#include <cassert>
#include <stdexcept>

namespace equibal {

CouplingNetwork::CouplingNetwork(int bodies, std::vector<Coupling> couplings)
    : bodies_(bodies), couplings_(std::move(couplings)), cut_set_(Eigen::MatrixXi::Zero(bodies - 1, couplings_.size())) {
    for (std::size_t c = 0; c < couplings_.size(); ++c) {
        const Coupling& k = couplings_[c];
        assert(k.from != k.to && k.from >= 0 && k.to >= 0 && k.from < bodies && k.to < bodies);
        first_unknown_.push_back(unknowns_);
        unknowns_ += k.unknowns();
        if (k.to > 0) cut_set_(k.to - 1, c) = +1;      // the action enters body `to`
        if (k.from > 0) cut_set_(k.from - 1, c) = -1;  // and its reaction acts on body `from`
    }
    if (unknowns_ != 3 * cuts() || 3 * cuts() > kMaxNetworkRows)
        throw std::logic_error("coupling network is not statically determinate or too large");
}

int CouplingNetwork::coupling_index(const std::string& name) const {
    for (std::size_t c = 0; c < couplings_.size(); ++c)
        if (couplings_[c].name == name) return static_cast<int>(c);
    throw std::logic_error("no coupling named " + name);
}

UnitScrews CouplingNetwork::unit_action_screws(int coupling, const NetworkPose& pose) const {
    const Coupling& k = couplings_[coupling];
    UnitScrews s(3, k.unknowns());
    switch (k.kind) {
        case CouplingKind::Revolute: {
            const Vector2d& p = pose.points[k.point];
            s.col(0) = force_screw(p, Vector2d::UnitX());
            s.col(1) = force_screw(p, Vector2d::UnitY());
            break;
        }
        case CouplingKind::Prismatic: {
            const Vector2d& p = pose.points[k.point];
            const Vector2d n = rotate90(pose.directions[k.direction].normalized());
            s.col(0) = force_screw(p, n);
            s.col(1) = couple_screw(1.0);
            break;
        }
        case CouplingKind::Couple:
            s.col(0) = couple_screw(1.0);
            break;
    }
    return s;
}

NetworkMatrix CouplingNetwork::action_matrix(const NetworkPose& pose) const {
    NetworkMatrix A = NetworkMatrix::Zero(3 * cuts(), unknowns_);
    for (std::size_t c = 0; c < couplings_.size(); ++c) {
        const UnitScrews s = unit_action_screws(static_cast<int>(c), pose);
        for (int cut = 0; cut < cuts(); ++cut)
            if (cut_set_(cut, c) != 0)
                A.block(3 * cut, first_unknown_[c], 3, s.cols()) = cut_set_(cut, c) * s;
    }
    return A;
}

GroundLoadMap CouplingNetwork::ground_load_map(const NetworkPose& pose) const {
    GroundLoadMap G = GroundLoadMap::Zero(3, unknowns_);
    for (std::size_t c = 0; c < couplings_.size(); ++c) {
        const Coupling& k = couplings_[c];
        if (k.from != 0 && k.to != 0) continue;
        // The ground's action on a body is a base reaction; the mechanism loads the base with its opposite.
        const double sign = k.from == 0 ? -1.0 : 1.0;
        G.block(0, first_unknown_[c], 3, k.unknowns()) = sign * unit_action_screws(static_cast<int>(c), pose);
    }
    return G;
}

Screw CouplingNetwork::coupling_action(int coupling, const NetworkPose& pose,
                                       const Eigen::Ref<const Eigen::VectorXd>& psi) const {
    const UnitScrews s = unit_action_screws(coupling, pose);
    return s * psi.segment(first_unknown_[coupling], s.cols());
}

}  // namespace equibal
