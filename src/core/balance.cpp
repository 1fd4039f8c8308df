#include "balance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace equibal {

namespace {

double peak(const std::vector<double>& curve) {
    double p = 0.0;
    for (double v : curve) p = std::max(p, std::abs(v));
    return p;
}

// 100 (1 - balanced / initial). A peak below 1e-9 of its scale is rounding (the torque of 3 states at 0, 180
// and 360 degrees, say): there is nothing to reduce, and the ratio of two such peaks means nothing, so 0.
double reduction(double initial, double balanced, double scale) {
    return initial > 1e-9 * scale ? 100.0 * (1.0 - balanced / initial) : 0.0;
}

// Eq. 8 literally, from the curves' force and torque coefficients: a sum of squares, so never negative,
// unlike the collapsed quadratic form near a perfect balance, where its terms cancel to rounding.
double objective_of(const Curves& c, double nu) {
    double f = 0.0;
    for (const DimensionlessState& d : c.coefficients) f += (1.0 - nu) * d.Pi4 * d.Pi4 + nu * d.Pi5 * d.Pi5;
    return f;
}

Peaks reductions(const Peaks& initial, const Peaks& balanced, const Mechanism& m) {
    // The scales of Eq. 6-7 with the coupler's length for x.
    const double force = m.total_mass() * m.coupler_length * m.omega() * m.omega();
    const double torque = force * m.coupler_length;
    return {reduction(initial.torque, balanced.torque, torque), reduction(initial.force_x, balanced.force_x, force),
            reduction(initial.force_y, balanced.force_y, force)};
}

}  // namespace

PreparedProblem prepare(const Problem& problem) {
    KinematicSweep kinematics = sweep(problem.mechanism, problem.settings.states);
    ShakingModel model = shaking_model(problem.mechanism, kinematics);
    std::vector<DimensionlessState> coefficients;
    coefficients.reserve(kinematics.size());
    for (int j = 0; j < kinematics.size(); ++j)
        coefficients.push_back(dimensionless(problem.mechanism, kinematics, j, Screw::Zero()));
    return {problem, std::move(kinematics), std::move(model), std::move(coefficients)};
}

Curves curves_at(const PreparedProblem& p, const DesignVector& z) {
    const Mechanism& m = p.problem.mechanism;
    const InertialParameters pi = inertial_parameters(m, z);
    const Scales scales = Scales::of(m);
    const int n = p.model.size();
    Curves c;
    for (auto* v : {&c.torque, &c.force_x, &c.force_y, &c.motor_torque}) v->reserve(n);
    c.joint_actions.reserve(n);
    c.coefficients.reserve(n);
    double sum_force = 0.0, sum_torque = 0.0;
    for (int j = 0; j < n; ++j) {
        const Loads loads = p.model.loads(j, pi);
        c.torque.push_back(loads.shaking(0));
        c.force_x.push_back(loads.shaking(1));
        c.force_y.push_back(loads.shaking(2));
        c.motor_torque.push_back(loads.motor_torque);
        c.joint_actions.push_back(loads.joint_actions);
        DimensionlessState d = p.kinematic_coefficients[j];
        d.Pi4 = force_coefficient(loads.shaking, p.model.slider_distance[j], scales);
        d.Pi5 = torque_coefficient(loads.shaking, p.model.slider_distance[j], scales);
        c.coefficients.push_back(d);
        sum_force += d.Pi4 * d.Pi4;
        sum_torque += d.Pi5 * d.Pi5;
    }
    c.peak = {peak(c.torque), peak(c.force_x), peak(c.force_y)};
    c.rms_force_coefficient = std::sqrt(sum_force / n);
    c.rms_torque_coefficient = std::sqrt(sum_torque / n);
    return c;
}

BalancingResult balance(const PreparedProblem& p, double nu) {
    const Mechanism& m = p.problem.mechanism;
    const DesignSpace& space = p.problem.design;
    const ObjectiveForm form = collapse_objective(p.model, nu, Scales::of(m));
    const Optimum optimum = optimize(form, m, space);

    BalancingResult r;
    r.crank_angle_deg.reserve(p.model.size());
    for (double phi : p.model.crank_angle) r.crank_angle_deg.push_back(phi * 180.0 / std::numbers::pi);
    r.z_initial = space.initial;
    r.z_balanced = optimum.z;
    r.initial = curves_at(p, space.initial);
    r.balanced = curves_at(p, optimum.z);
    r.objective_initial = objective_of(r.initial, nu);
    r.objective_balanced = objective_of(r.balanced, nu);
    r.reduction_percent = reductions(r.initial.peak, r.balanced.peak, m);
    r.no_effect = optimum.no_effect;
    r.optimizer = optimum.report;
    return r;
}

BalancingResult balance(const Problem& problem) { return balance(prepare(problem), problem.settings.nu); }

std::vector<ParetoPoint> pareto_front(const PreparedProblem& p, int nu_steps) {
    std::vector<ParetoPoint> front;
    const Curves initial = curves_at(p, p.problem.design.initial);
    for (int k = 0; k < nu_steps; ++k) {
        const double nu = nu_steps == 1 ? p.problem.settings.nu : static_cast<double>(k) / (nu_steps - 1);
        const ObjectiveForm form = collapse_objective(p.model, nu, Scales::of(p.problem.mechanism));
        const Optimum optimum = optimize(form, p.problem.mechanism, p.problem.design);
        const Curves balanced = curves_at(p, optimum.z);
        front.push_back({nu, objective_of(balanced, nu), balanced.rms_force_coefficient, balanced.rms_torque_coefficient,
                         reductions(initial.peak, balanced.peak, p.problem.mechanism), optimum.z});
    }
    return front;
}

}  // namespace equibal
