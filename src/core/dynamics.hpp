#pragma once
// Inverse dynamics of the slider-crank with Davies' method: the coupling network, the loads at one state
// straight from the point masses (the direct path), and the regressor that makes every load linear in the
// links' inertial parameters (the fast path). Both use the same network solve.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "davies.hpp"
#include "equimomental.hpp"
#include "kinematics.hpp"
#include "mechanism.hpp"

namespace equibal {

enum Body { kGround = 0, kCrank = 1, kCoupler = 2, kSlider = 3 };
enum Point { kPointO = 0, kPointB = 1, kPointC = 2 };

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

// pi(z) = [pi_crank; pi_coupler], each (m xC, m yC, m (r^2 + xC^2 + yC^2)), and its Jacobian d pi / d z.
using InertialParameters = Eigen::Matrix<double, 6, 1>;
InertialParameters inertial_parameters(const Mechanism& mechanism, const DesignVector& z);
Eigen::Matrix<double, 6, 6> inertial_parameters_jacobian(const Mechanism& mechanism, const DesignVector& z);

// At one state every joint action is psi = joints * pi + joints0, hence shaking = Y pi + y0.
struct StateRegressor {
    Eigen::Matrix<double, kJointUnknowns, 6> joints;
    JointActions joints0;
    Eigen::Matrix<double, 3, 6> shaking;  // Y
    Screw shaking0;                       // y0
};

struct ShakingModel {
    std::vector<StateRegressor> states;
    std::vector<double> crank_angle;      // [rad]
    std::vector<double> slider_distance;  // x_j = |OC| [m], the length of Eq. 6-7
    int size() const { return static_cast<int>(states.size()); }
    Loads loads(int j, const InertialParameters& pi) const;
};
ShakingModel shaking_model(const Mechanism& mechanism, const KinematicSweep& kinematics);

}  // namespace equibal
