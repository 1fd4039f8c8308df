#pragma once
// Davies' method for the statics of a planar coupling network (docs/method.md). The network is data: bodies,
// couplings between them, and the cut-set matrix. With D'Alembert's inertial actions as known external
// actions on each moving body, one linear solve per state gives every unknown coupling action.
#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "planar.hpp"
#include "planar_linkage.hpp"

namespace equibal {

enum class CouplingKind {
    Revolute,   // a force of any direction through a point: 2 unknowns
    Prismatic,  // a force normal to the slide and a couple: 2 unknowns
    Couple,     // a pure couple (a motor): 1 unknown
};

struct Coupling {
    std::string name;
    CouplingKind kind;
    int from;            // the unknown magnitudes are the action of body `from` on body `to`
    int to;
    int point = -1;      // revolute: where it acts; prismatic: a point of the slide line (index into pose.points)
    int direction = -1;  // prismatic: the slide direction (index into pose.directions)

    int unknowns() const { return kind == CouplingKind::Couple ? 1 : 2; }
};

// Where the couplings are at one state: the points and directions they refer to by index.
struct NetworkPose {
    std::span<const Vector2d> points;
    std::span<const Vector2d> directions;
};

inline constexpr int kMaxNetworkRows = 3 * kMaxMovingBodies;  // the storage below never allocates
using NetworkMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxNetworkRows, kMaxNetworkRows>;
using UnitScrews = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 2>;
using GroundLoadMap = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxNetworkRows>;

class CouplingNetwork {
public:
    // Body 0 is the ground. The network must be statically determinate: 3 (bodies - 1) unknowns.
    CouplingNetwork(int bodies, std::vector<Coupling> couplings);
    CouplingNetwork() = default;  // no bodies: a placeholder until a linkage model assigns its network

    int bodies() const { return bodies_; }
    int cuts() const { return bodies_ - 1; }  // one cut around each moving body
    int unknowns() const { return unknowns_; }
    const std::vector<Coupling>& couplings() const { return couplings_; }
    int first_unknown(int coupling) const { return first_unknown_[coupling]; }
    int coupling_index(const std::string& name) const;
    // Q: +1 where a coupling's action enters the cut's body, -1 where it leaves it, 0 elsewhere.
    const Eigen::MatrixXi& cut_set() const { return cut_set_; }

    // The unit action screws of one coupling at a pose (3 x unknowns of that coupling).
    UnitScrews unit_action_screws(int coupling, const NetworkPose& pose) const;
    // The network unit action matrix of the unknowns: 3 rows per cut, each column a unit screw times its Q entry.
    NetworkMatrix action_matrix(const NetworkPose& pose) const;
    // The load that the mechanism puts on the ground as a linear map of the unknowns (Eq. 5, sign included).
    GroundLoadMap ground_load_map(const NetworkPose& pose) const;
    // The action of coupling c (of its `from` body on its `to` body) for solved magnitudes psi.
    Screw coupling_action(int coupling, const NetworkPose& pose, const Eigen::Ref<const Eigen::VectorXd>& psi) const;

private:
    int bodies_ = 0;
    std::vector<Coupling> couplings_;
    std::vector<int> first_unknown_;
    int unknowns_ = 0;
    Eigen::MatrixXi cut_set_;
};

// Equilibrium of every cut, A psi + external = 0, for each column of `external` (3 rows per cut: the
// known actions on each moving body, stacked). Returns psi, one column per column of `external`.
template <class External>
auto solve_network(const CouplingNetwork& network, const NetworkPose& pose, const External& external) {
    const NetworkMatrix A = network.action_matrix(pose);
    return Eigen::PartialPivLU<NetworkMatrix>(A).solve(-external).eval();
}

}  // namespace equibal

namespace equibal {

// The same equilibrium, solved faster for networks whose slide directions do not move (prismatic joints on
// the ground, or none). Then every unit action screw is [p x f + c; f] with f and c the same at every pose and
// p the coupling's point, so the force rows F of the action matrix never change and only the moment rows T do.
// F is split once into 2 cuts independent columns F_B and the rest F_N; eliminating
// psi_B = -F_B^-1 (e_F + F_N psi_N) leaves, per pose, the cuts x cuts Schur complement T_N - T_B F_B^-1 F_N.
template <int Cuts>
class FixedDirectionSolver {
public:
    static constexpr int kUnknowns = 3 * Cuts;

    FixedDirectionSolver(const CouplingNetwork& network, std::span<const Vector2d> directions) {
        if (network.cuts() != Cuts) throw std::logic_error("FixedDirectionSolver: wrong number of cuts");
        // With every point at the origin a unit screw reads [c; f].
        const std::vector<Vector2d> origin(kMaxNetworkRows, Vector2d::Zero());
        const NetworkPose at_origin{origin, directions};
        Eigen::Matrix<double, Cuts, kUnknowns> sign;  // the cut-set matrix, one column per unknown
        for (int c = 0; c < static_cast<int>(network.couplings().size()); ++c) {
            const Coupling& coupling = network.couplings()[c];
            const UnitScrews s = network.unit_action_screws(c, at_origin);
            for (int i = 0; i < coupling.unknowns(); ++i) {
                const int k = network.first_unknown(c) + i;
                unit_[k] = {std::max(coupling.point, 0), s.col(i).tail<2>(), s(0, i)};
                for (int cut = 0; cut < Cuts; ++cut) sign(cut, k) = network.cut_set()(cut, c);
                ground_sign_[k] = coupling.from == 0 ? -1.0 : coupling.to == 0 ? 1.0 : 0.0;
                // Couplings between moving bodies do not load the ground.
                if (ground_sign_[k] != 0.0) ground_unknown_[ground_unknowns_++] = k;
            }
        }
        Eigen::Matrix<double, 2 * Cuts, kUnknowns> F;
        for (int k = 0; k < kUnknowns; ++k)
            for (int cut = 0; cut < Cuts; ++cut) F.col(k).template segment<2>(2 * cut) = sign(cut, k) * unit_[k].force;
        // Column pivoting picks the basic columns: the best conditioned F_B.
        const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 2 * Cuts, kUnknowns>> qr(F);
        if (qr.rank() != 2 * Cuts) throw std::logic_error("FixedDirectionSolver: force equations are singular");
        Eigen::Matrix<double, 2 * Cuts, kUnknowns> F_ordered;  // [F_B F_N]
        for (int k = 0; k < kUnknowns; ++k) {
            order_[k] = qr.colsPermutation().indices()(k);
            F_ordered.col(k) = F.col(order_[k]);
            ordered_sign_.col(k) = sign.col(order_[k]);
        }
        FB_inverse_ = F_ordered.template leftCols<2 * Cuts>().inverse();
        K_ = FB_inverse_ * F_ordered.template rightCols<Cuts>();
    }

    // psi for several load cases at once, at the pose with these points. `cases` holds one case per row:
    // the known actions on each moving body, 3 entries per cut (moment, fx, fy), as in solve_network's
    // columns; the answer holds each case's psi as a row. The work that depends on the pose alone (T, the
    // Schur complement and its inverse) is done once for all the cases.
    template <class Cases>
    Eigen::Matrix<double, Cases::RowsAtCompileTime, kUnknowns> solve(std::span<const Vector2d> points,
                                                                     const Cases& cases) const {
        constexpr int Rows = Cases::RowsAtCompileTime;
        Eigen::Matrix<double, Cuts, kUnknowns> T;  // moment rows, columns in [B N] order
        for (int k = 0; k < kUnknowns; ++k) T.col(k) = ordered_sign_.col(k) * moment(order_[k], points);
        Eigen::Matrix<double, Rows, 2 * Cuts> eF;
        Eigen::Matrix<double, Rows, Cuts> eT;
        for (int cut = 0; cut < Cuts; ++cut) {
            eT.col(cut) = cases.col(3 * cut);
            eF.template middleCols<2>(2 * cut) = cases.template middleCols<2>(3 * cut + 1);
        }
        // The elimination of the class comment, transposed because the cases are rows.
        const auto TB = T.template leftCols<2 * Cuts>();
        const Eigen::Matrix<double, Rows, 2 * Cuts> FBe = eF * FB_inverse_.transpose();  // (F_B^-1 e_F)^T
        const Eigen::Matrix<double, Cuts, Cuts> S = T.template rightCols<Cuts>() - TB * K_;
        const Eigen::Matrix<double, Rows, Cuts> psiN = (FBe * TB.transpose() - eT) * S.transpose().inverse();
        const Eigen::Matrix<double, Rows, 2 * Cuts> psiB = -FBe - psiN * K_.transpose();
        Eigen::Matrix<double, Rows, kUnknowns> psi;
        for (int k = 0; k < 2 * Cuts; ++k) psi.col(order_[k]) = psiB.col(k);
        for (int k = 0; k < Cuts; ++k) psi.col(order_[2 * Cuts + k]) = psiN.col(k);
        return psi;
    }

    // The load on the ground (CouplingNetwork::ground_load_map times psi) for the cases in the rows of psi,
    // at the pose with these points: one screw per row.
    template <class Psi>
    Eigen::Matrix<double, Psi::RowsAtCompileTime, 3> ground_load(std::span<const Vector2d> points, const Psi& psi) const {
        Eigen::Matrix<double, Psi::RowsAtCompileTime, 3> load = Eigen::Matrix<double, Psi::RowsAtCompileTime, 3>::Zero();
        for (int i = 0; i < ground_unknowns_; ++i) {
            const int k = ground_unknown_[i];
            const double sign = ground_sign_[k];
            load.col(0) += (sign * moment(k, points)) * psi.col(k);
            load.col(1) += (sign * unit_[k].force.x()) * psi.col(k);
            load.col(2) += (sign * unit_[k].force.y()) * psi.col(k);
        }
        return load;
    }

private:
    struct UnitScrew {
        int point;       // where the force acts
        Vector2d force;  // f
        double couple;   // c
    };
    double moment(int k, std::span<const Vector2d> points) const {
        return cross(points[unit_[k].point], unit_[k].force) + unit_[k].couple;
    }

    std::array<UnitScrew, kUnknowns> unit_;
    std::array<double, kUnknowns> ground_sign_;
    std::array<int, kUnknowns> ground_unknown_;  // the unknowns of couplings with the ground
    int ground_unknowns_ = 0;
    std::array<int, kUnknowns> order_;          // basic columns first, then the rest
    Eigen::Matrix<double, Cuts, kUnknowns> ordered_sign_;  // the cut-set matrix per unknown, in that order
    Eigen::Matrix<double, 2 * Cuts, 2 * Cuts> FB_inverse_;
    Eigen::Matrix<double, 2 * Cuts, Cuts> K_;  // F_B^-1 F_N
};

}  // namespace equibal
