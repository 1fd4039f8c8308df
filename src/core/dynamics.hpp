#pragma once
// Inverse dynamics of a linkage model with Davies' method: the loads at one state straight from the point
// masses (the direct path), and the regressor that makes every load linear in the designed bodies' inertial
// parameters (the fast path). Both use the model's coupling network; neither knows which linkage it is.
#include <array>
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
using JointActions = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kMaxDesignedLinks, 1>;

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
// shaking = Y pi + y0 with Y = [Y_1 Y_2 ...] and y0 = sum e_i. The joint actions need the whole network.
// The fast solve serves networks of this many moving bodies (the slider-crank's and the four-bar's); a
// linkage with more has the direct path (loads_direct) until the regressor is given a solver for its size.
inline constexpr int kRegressorCuts = 3;

struct StateRegressor {
    StateRegressor() {}  // left unset, not zeroed: shaking_model() sets every entry, one state at a time
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3 * kRegressorCuts> shaking;  // Y
    Screw shaking0;                                 // y0
    std::array<Screw, kRegressorCuts> known0;       // e_i per moving body, in cut order
};

struct ShakingModel {
    std::vector<StateRegressor> states;
    std::vector<double> crank_angle;            // [rad]
    std::vector<double> characteristic_length;  // x_j of Eq. 6-7 [m]
    std::array<int, kRegressorCuts> design_block{};  // per moving body: its block in z and pi, or -1
    int motor_unknown = -1;
    FixedDirectionSolver<kRegressorCuts> network;    // Davies' solve for the model's coupling network
    int size() const { return static_cast<int>(states.size()); }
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
};

template <std::size_t N>
std::array<Loads, N> ShakingModel::loads(const KinematicData& data, int j,
                                         const std::array<InertialParameters, N>& pi) const {
    constexpr int kUnknowns = 3 * kRegressorCuts;
    const StateRegressor& s = states[j];
    Eigen::Matrix<double, N, kUnknowns> known;  // one load case per design: the known actions on the cuts
    for (std::size_t d = 0; d < N; ++d)
        for (int cut = 0; cut < kRegressorCuts; ++cut) {
            const int block = design_block[cut];
            if (block < 0) {
                known.template block<1, 3>(d, 3 * cut) = s.known0[cut].transpose();
            } else {
                known.template block<1, 3>(d, 3 * cut) =
                    (s.shaking.template middleCols<3>(block) * pi[d].template segment<3>(block) + s.known0[cut]).transpose();
            }
        }
    const std::span<const Vector2d> at(data.positions(j), data.point_count);
    const Eigen::Matrix<double, N, kUnknowns> psi = network.solve(at, known);
    const Eigen::Matrix<double, N, 3> shaking = network.ground_load(at, psi);
    std::array<Loads, N> out;
    for (std::size_t d = 0; d < N; ++d) {  // member by member: a Loads temporary would be copied (a memcpy call)
        out[d].shaking = shaking.row(d).transpose();
        out[d].motor_torque = psi(d, motor_unknown);
        out[d].joint_actions = psi.row(d).transpose();
    }
    return out;
}
ShakingModel shaking_model(const LinkageModel& model, const KinematicData& data);

}  // namespace equibal
