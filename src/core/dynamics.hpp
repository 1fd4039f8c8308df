#pragma once
// Inverse dynamics of the slider-crank with Davies' method: the coupling network, the loads at one state
// straight from the point masses (the direct path), and the regressor that makes every load linear in the
// links' inertial parameters (the fast path). Both use the same network solve.
#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "davies.hpp"
#include "equimomental.hpp"
#include "kinematics.hpp"
#include "mechanism.hpp"

namespace equibal {

enum Body { kGround = 0, kCrank = 1, kCoupler = 2, kSlider = 3 };
enum Point { kPointO = 0, kPointB = 1, kPointC = 2 };
// Their names, in the order of Body and Point: what the description of a solved problem calls them.
inline constexpr std::array<std::string_view, 4> kBodyNames = {"ground", "crank", "coupler", "slider"};
inline constexpr std::array<std::string_view, 3> kPointNames = {"O", "B", "C"};

// Ground, crank, coupler, slider; couplings O (revolute 0-1), B (revolute 1-2), C (revolute 2-3),
// P (prismatic 0-3, along u_AC through C) and M (the motor couple 0-1).
const CouplingNetwork& slider_crank_network();
inline constexpr int kJointUnknowns = 9;
// Index of the motor torque among the unknowns: the couple of the motor on the crank [N m].
int motor_unknown();

// Everything the loads at one state depend on.
struct SliderCrankState {
    std::array<Vector2d, 3> points;      // O, B, C [m]
    std::array<Vector2d, 1> directions;  // u_AC
    LinkMotion crank;                    // O -> B
    LinkMotion coupler;                  // B -> C
    Vector2d slider_acceleration;        // ddC [m/s^2]

    NetworkPose pose() const { return {points, directions}; }
};
SliderCrankState state_at(const Mechanism& mechanism, const KinematicSweep& kinematics, int j);

using JointActions = Eigen::Matrix<double, kJointUnknowns, 1>;

struct Loads {
    Screw shaking;              // the load on the base, moment about the origin (Eq. 5)
    double motor_torque;        // of the motor on the crank [N m]
    JointActions joint_actions; // psi: O (fx, fy), B (fx, fy), C (fx, fy), P (normal force, couple), M
};

// The direct path: point masses (Sec. 2) -> inertial screws (Eq. 2) -> Davies' solve -> Eq. 5.
Loads loads_direct(const Mechanism& mechanism, const SliderCrankState& state, const DesignVector& z);

// A designed link's inertia at design z: its block (r, xC, yC) of z with its mass.
LinkInertia link_inertia(const DesignedLink& link, const DesignVector& z);

// pi(z) = [pi_crank; pi_coupler], each (m xC, m yC, m (r^2 + xC^2 + yC^2)), and its Jacobian d pi / d z.
using InertialParameters = Eigen::Matrix<double, 6, 1>;
InertialParameters inertial_parameters(const Mechanism& mechanism, const DesignVector& z);
// RadiusVariable::Squared differentiates by s = r^2 in place of each radius r (the optimiser's variable,
// in which d pi_3 / d s = m does not vanish at r = 0).
enum class RadiusVariable { Radius, Squared };
Eigen::Matrix<double, 6, 6> inertial_parameters_jacobian(const Mechanism& mechanism, const DesignVector& z,
                                                         RadiusVariable radius = RadiusVariable::Radius);

// At one state each moving body's inertial screw (Eq. 2) is linear in its link's inertial parameters: the
// crank's Y_1 pi_1 + e_1, the coupler's Y_2 pi_2 + e_2 and the slider's e_3 (a point mass at C, not designed).
// The cut around all three moving bodies (the sum of their cuts) is crossed only by the ground's couplings
// O, P and M, so its equilibrium is Eq. 5 without a solve: shaking = Y pi + y0 with Y = [Y_1 Y_2] and
// y0 = e_1 + e_2 + e_3. The joint actions need the whole network: ShakingModel::loads.
struct StateRegressor {
    Eigen::Matrix<double, 3, 6> shaking;  // Y
    Screw shaking0;                       // y0
    std::array<Screw, 3> known0;          // e_1, e_2, e_3
    std::array<Vector2d, 3> points;       // O, B, C [m]
};

struct ShakingModel {
    std::vector<StateRegressor> states;
    std::vector<double> crank_angle;      // [rad]
    std::vector<double> slider_distance;  // x_j = |OC| [m], the length of Eq. 6-7
    FixedDirectionSolver<3> network;      // Davies' solve for the slider-crank's coupling network
    int size() const { return static_cast<int>(states.size()); }
    // Y pi + y0 at state j (the shaking screw without the joint actions).
    Screw shaking(int j, const InertialParameters& pi) const;
    // Every load at state j for N designs at once (one solve serves them all, at the cost of one): the known
    // actions Y_i pi_i + e_i on each cut, Davies' solve for the joint actions, and Eq. 5 from the ground's.
    template <std::size_t N>
    std::array<Loads, N> loads(int j, const std::array<InertialParameters, N>& pi) const;
    Loads loads(int j, const InertialParameters& pi) const { return loads<1>(j, {pi})[0]; }
};

template <std::size_t N>
std::array<Loads, N> ShakingModel::loads(int j, const std::array<InertialParameters, N>& pi) const {
    const StateRegressor& s = states[j];
    Eigen::Matrix<double, N, 9> known;  // one load case per design: the known actions on the three cuts
    for (std::size_t d = 0; d < N; ++d) {
        known.template block<1, 3>(d, 0) = (s.shaking.leftCols<3>() * pi[d].template head<3>() + s.known0[0]).transpose();
        known.template block<1, 3>(d, 3) = (s.shaking.rightCols<3>() * pi[d].template tail<3>() + s.known0[1]).transpose();
        known.template block<1, 3>(d, 6) = s.known0[2].transpose();
    }
    const Eigen::Matrix<double, N, 9> psi = network.solve(s.points, known);
    const Eigen::Matrix<double, N, 3> shaking = network.ground_load(s.points, psi);
    std::array<Loads, N> out;
    for (std::size_t d = 0; d < N; ++d) out[d] = {shaking.row(d).transpose(), psi(d, motor_unknown()), psi.row(d).transpose()};
    return out;
}
ShakingModel shaking_model(const Mechanism& mechanism, const KinematicSweep& kinematics);

}  // namespace equibal
