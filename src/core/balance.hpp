#pragma once
// The whole procedure for one problem: kinematics once, the regressor once, the collapsed objective, the
// optimum, and the curves of the initial and the balanced mechanism.
#include <array>
#include <vector>

#include "dynamics.hpp"
#include "mechanism.hpp"
#include "model.hpp"
#include "objective.hpp"
#include "optimize.hpp"
#include "values.hpp"

namespace equibal {

struct Curves {
    std::vector<double> torque, force_x, force_y;  // the shaking screw on the base (Eq. 5) [N m, N, N]
    std::vector<double> motor_torque;              // [N m]
    // Every coupling's unknowns (see Loads), state after state, `unknowns` numbers each: one flat array, so
    // that filling it copies no dynamic-size vector per state.
    std::vector<double> joint_actions;
    int unknowns = 0;
    Eigen::Map<const Eigen::VectorXd> joint_actions_at(int j) const {
        return {joint_actions.data() + static_cast<std::size_t>(j) * unknowns, unknowns};
    }
    std::vector<DimensionlessState> coefficients;  // Pi1..Pi5
    Peaks peak;
    double rms_force_coefficient;   // sqrt(mean Pi4^2)
    double rms_torque_coefficient;  // sqrt(mean Pi5^2)
};

struct BalancingResult {
    double nu;  // the weight of Eq. 8 it was balanced for
    std::vector<double> crank_angle_deg;
    DesignVector z_initial, z_balanced;
    double objective_initial, objective_balanced;
    Curves initial, balanced;
    Peaks reduction_percent;  // 100 (1 - peak_balanced / peak_initial)
    std::vector<int> no_effect;
    OptimizerReport optimizer;
};

// The pieces that do not depend on nu or z, built once per mechanism.
struct PreparedProblem {
    Problem problem;
    LinkageModel linkage;     // the model every stage loops over
    KinematicData kinematics; // every point's motion per state, and Pi1..Pi3
    ShakingModel regressor;   // the loads as linear functions of the inertial parameters
};
PreparedProblem prepare(const Problem& problem);
// The same with a model given (the tests give a preset's model its planar path's kinematics).
PreparedProblem prepare(const Problem& problem, LinkageModel linkage);

BalancingResult balance(const PreparedProblem& prepared, double nu);
BalancingResult balance(const Problem& problem);

// The curves of the mechanism at design z: every load from Davies' solve at each state.
Curves curves_at(const PreparedProblem& prepared, const DesignVector& z);
// The curves of two designs in one pass: a solve at each state serves both, at the cost of one.
std::array<Curves, 2> curves_at(const PreparedProblem& prepared, const DesignVector& a, const DesignVector& b);

// The optimum for nu = 0, 1/(steps-1), ..., 1: the force-moment trade-off.
std::vector<ParetoPoint> pareto_front(const PreparedProblem& prepared, int nu_steps);

}  // namespace equibal
