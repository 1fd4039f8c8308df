#pragma once
// Inverse dynamics of a linkage model with Davies' method: the loads at one state straight from the point
// masses (the direct path), and the regressor that makes every load linear in the designed bodies' inertial
// parameters (the fast path). Both use the model's coupling network; neither knows which linkage it is.
#include <array>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "davies.hpp"
#include "equimomental.hpp"
#include "mechanism.hpp"
#include "model.hpp"

namespace equibal {

// Every coupling's unknown magnitudes, in the network's order (a revolute's (fx, fy), a slide's normal force
// and couple, the motor's torque).
using JointActions = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNetworkRows, 1>;

struct Loads {
    Screw shaking;              // the load on the base, moment about the origin (Eq. 5)
    double motor_torque;        // of the motor on the driven body [N m]
    JointActions joint_actions; // psi
};

// The points and slide directions that the model's couplings refer to at state j.
NetworkPose network_pose(const LinkageModel& model, const KinematicData& data, int j);

// The direct path: point masses (Sec. 2) -> inertial screws (Eq. 2) -> Davies' solve -> Eq. 5.
Loads loads_direct(const LinkageModel& model, const KinematicData& data, int j, const DesignVector& z);

// pi(z): per designed body, in the order of z, (m xC, m yC, m (r^2 + xC^2 + yC^2)); and d pi / d z.
using InertialParameters = DesignVector;
using DesignMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDesignSize, kMaxDesignSize>;
InertialParameters inertial_parameters(const LinkageModel& model, const DesignVector& z);
// RadiusVariable::Squared differentiates by s = r^2 in place of each radius r (the optimiser's variable,
// in which d pi_3 / d s = m does not vanish at r = 0).
enum class RadiusVariable { Radius, Squared };
DesignMatrix inertial_parameters_jacobian(const LinkageModel& model, const DesignVector& z,
                                          RadiusVariable radius = RadiusVariable::Radius);

// At one state each moving body's inertial screw (Eq. 2) is linear in its inertial parameters: a designed
// body's is Y_i pi_i + e_i, a point mass's is e_i. The cut around all moving bodies (the sum of their cuts)
// is crossed only by the ground's couplings, so its equilibrium is Eq. 5 without a solve:
// shaking = Y pi + y0 with Y = [Y_1 Y_2 ...] and y0 = sum e_i. The joint actions need the whole network:
// networks of three moving bodies whose slides are all on the ground (the slider-crank's and the four-bar's)
// have the fast solve FixedDirectionSolver<3>; any other network is solved by LU at each state, with the
// slide directions of that state.
inline constexpr int kRegressorCuts = 3;

struct StateRegressor {
    StateRegressor() {}  // left unset, not zeroed: shaking_model() sets every entry, one state at a time
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDesignSize> shaking;  // Y
    Screw shaking0;                                 // y0
};

struct ShakingModel {
    std::vector<StateRegressor> states;
    std::vector<double> crank_angle;            // [rad]
    std::vector<double> characteristic_length;  // x_j of Eq. 6-7 [m]
    std::vector<Screw> known0;                  // e_i per state and moving body: [state * cuts + cut]
    std::vector<int> design_block;              // per moving body: its block in z and pi, or -1
    int cuts = 0;                               // moving bodies
    int motor_unknown = -1;
    CouplingNetwork network;                    // Davies' network of the model
    std::vector<Vector2d> fixed_directions;     // the slides' directions when they never move
    // The fast solve, where the network has kRegressorCuts cuts and no slide on a moving body; else empty.
    std::optional<FixedDirectionSolver<kRegressorCuts>> fast;
    int size() const { return static_cast<int>(states.size()); }
    const Screw& known(int j, int cut) const { return known0[static_cast<std::size_t>(j) * cuts + cut]; }
    // Y pi + y0 at state j (the shaking screw without the joint actions).
    Screw shaking(int j, const InertialParameters& pi) const;
    // Every load at state j of `data` (the kinematics it was built from) for N designs at once (one solve
    // serves them all, at the cost of one): the known actions Y_i pi_i + e_i on each cut, Davies' solve for
    // the joint actions, and Eq. 5 from the ground's.
    template <std::size_t N>
    std::array<Loads, N> loads(const KinematicData& data, int j, const std::array<InertialParameters, N>& pi) const;
    Loads loads(const KinematicData& data, int j, const InertialParameters& pi) const {
        return loads<1>(data, j, {pi})[0];
    }

private:
    // The known actions on cut `cut` at state j for inertial parameters pi.
    Screw known_action(int j, int cut, const InertialParameters& pi) const {
        const int block = design_block[static_cast<std::size_t>(cut)];
        if (block < 0) return known(j, cut);
        return states[static_cast<std::size_t>(j)].shaking.template middleCols<3>(block) * pi.template segment<3>(block) +
               known(j, cut);
    }
    template <std::size_t N>
    std::array<Loads, N> loads_by_lu(const KinematicData& data, int j, const std::array<InertialParameters, N>& pi) const;
};

template <std::size_t N>
std::array<Loads, N> ShakingModel::loads(const KinematicData& data, int j,
                                         const std::array<InertialParameters, N>& pi) const {
    if (!fast) return loads_by_lu(data, j, pi);
    constexpr int kUnknowns = 3 * kRegressorCuts;
    Eigen::Matrix<double, N, kUnknowns> known;  // one load case per design: the known actions on the cuts
    for (std::size_t d = 0; d < N; ++d)
        for (int cut = 0; cut < kRegressorCuts; ++cut)
            known.template block<1, 3>(d, 3 * cut) = known_action(j, cut, pi[d]).transpose();
    const std::span<const Vector2d> at(data.positions(j), data.point_count);
    const Eigen::Matrix<double, N, kUnknowns> psi = fast->solve(at, known);
    const Eigen::Matrix<double, N, 3> shaking = fast->ground_load(at, psi);
    std::array<Loads, N> out;
    for (std::size_t d = 0; d < N; ++d) {  // member by member: a Loads temporary would be copied (a memcpy call)
        out[d].shaking = shaking.row(d).transpose();
        out[d].motor_torque = psi(d, motor_unknown);
        out[d].joint_actions = psi.row(d).transpose();
    }
    return out;
}

template <std::size_t N>
std::array<Loads, N> ShakingModel::loads_by_lu(const KinematicData& data, int j,
                                               const std::array<InertialParameters, N>& pi) const {
    Eigen::MatrixXd known(3 * cuts, static_cast<Eigen::Index>(N));
    for (std::size_t d = 0; d < N; ++d)
        for (int cut = 0; cut < cuts; ++cut) known.block<3, 1>(3 * cut, static_cast<Eigen::Index>(d)) = known_action(j, cut, pi[d]);
    const std::span<const Vector2d> directions =
        data.slide_count > 0 ? data.directions(j) : std::span<const Vector2d>(fixed_directions);
    const NetworkPose pose{std::span<const Vector2d>(data.positions(j), data.point_count), directions};
    const Eigen::MatrixXd A = network.action_matrix(pose);
    const Eigen::MatrixXd psi = Eigen::PartialPivLU<Eigen::MatrixXd>(A).solve(-known);
    const Eigen::MatrixXd shaking = network.ground_load_map(pose) * psi;
    std::array<Loads, N> out;
    for (std::size_t d = 0; d < N; ++d) {
        const auto column = static_cast<Eigen::Index>(d);
        out[d].shaking = shaking.col(column);
        out[d].motor_torque = psi(motor_unknown, column);
        out[d].joint_actions = psi.col(column);
    }
    return out;
}
ShakingModel shaking_model(const LinkageModel& model, const KinematicData& data);

}  // namespace equibal
