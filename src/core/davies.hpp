#pragma once
// Davies' method for the statics of a planar coupling network (METHOD.md). The network is data: bodies,
// couplings between them, and the cut-set matrix. With D'Alembert's inertial actions as known external
// actions on each moving body, one linear solve per state gives every unknown coupling action.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "planar.hpp"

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

inline constexpr int kMaxNetworkRows = 24;  // 8 moving bodies; the storage below never allocates
using NetworkMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxNetworkRows, kMaxNetworkRows>;
using NetworkVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNetworkRows, 1>;
using UnitScrews = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 2>;
using GroundLoadMap = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxNetworkRows>;

class CouplingNetwork {
public:
    // Body 0 is the ground. The network must be statically determinate: 3 (bodies - 1) unknowns.
    CouplingNetwork(int bodies, std::vector<Coupling> couplings);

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
    int bodies_;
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
