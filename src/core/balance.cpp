#include "balance.hpp"
#include "summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace equibal {

namespace {

double peak(const std::vector<double>& curve) { return stats_of(curve).peak; }


// Eq. 8 literally, from the curves' force and torque coefficients: a sum of squares, so never negative,
// unlike the collapsed quadratic form near a perfect balance, where its terms cancel to rounding.
double objective_of(const Curves& c, double nu) { return objective_from_coefficients(c.coefficients, nu); }

// The changes of the three peaks with the description's scales (describe.cpp): the longest link for L.
std::array<Change, 3> peak_changes(const Peaks& initial, const Peaks& balanced, const LinkageModel& m) {
    double longest = 0.0;
    for (const BodyModel& body : m.bodies) longest = std::max(longest, body.length);
    const RoundingScales s = rounding_scales(m.total_mass, longest, m.omega);
    return {change_of(initial.torque, balanced.torque, s.torque), change_of(initial.force_x, balanced.force_x, s.force),
            change_of(initial.force_y, balanced.force_y, s.force)};
}

Peaks reductions(const std::array<Change, 3>& c) { return {c[0].reduction(), c[1].reduction(), c[2].reduction()}; }

}  // namespace

PreparedProblem prepare(const Problem& problem) { return prepare(problem, linkage_model(problem.mechanism)); }

PreparedProblem prepare(const Problem& problem, LinkageModel linkage) {
    KinematicData data = kinematics(linkage, problem.settings.states);
    ShakingModel regressor = shaking_model(linkage, data);
    return {problem, std::move(linkage), std::move(data), std::move(regressor)};
}

namespace {

// The curves of N designs, from one pass over the states (one Davies solve per state serves all N).
template <std::size_t N>
std::array<Curves, N> curves_of(const PreparedProblem& p, const std::array<DesignVector, N>& z) {
    const Scales scales = Scales::of(p.linkage);
    const int n = p.regressor.size();
    std::array<InertialParameters, N> pi;
    std::array<Curves, N> curves;
    for (std::size_t d = 0; d < N; ++d) {
        pi[d] = inertial_parameters(p.linkage, z[d]);
        Curves& c = curves[d];
        for (auto* v : {&c.torque, &c.force_x, &c.force_y, &c.motor_torque}) v->reserve(n);
        c.unknowns = p.linkage.network.unknowns();
        c.joint_actions.reserve(static_cast<std::size_t>(n) * c.unknowns);
        c.coefficients.reserve(n);
    }
    std::array<double, N> sum_force{}, sum_torque{};
    for (int j = 0; j < n; ++j) {
        const std::array<Loads, N> loads = p.regressor.loads(p.kinematics, j, pi);
        for (std::size_t d = 0; d < N; ++d) {
            Curves& c = curves[d];
            c.torque.push_back(loads[d].shaking(0));
            c.force_x.push_back(loads[d].shaking(1));
            c.force_y.push_back(loads[d].shaking(2));
            c.motor_torque.push_back(loads[d].motor_torque);
            const JointActions& psi = loads[d].joint_actions;
            c.joint_actions.insert(c.joint_actions.end(), psi.data(), psi.data() + psi.size());
            DimensionlessState coefficients = p.kinematics.kinematic_groups[j];
            coefficients.Pi4 = force_coefficient(loads[d].shaking, p.kinematics.characteristic_length[j], scales);
            coefficients.Pi5 = torque_coefficient(loads[d].shaking, p.kinematics.characteristic_length[j], scales);
            c.coefficients.push_back(coefficients);
            sum_force[d] += coefficients.Pi4 * coefficients.Pi4;
            sum_torque[d] += coefficients.Pi5 * coefficients.Pi5;
        }
    }
    for (std::size_t d = 0; d < N; ++d) {
        Curves& c = curves[d];
        c.peak = {peak(c.torque), peak(c.force_x), peak(c.force_y)};
        c.rms_force_coefficient = std::sqrt(sum_force[d] / n);
        c.rms_torque_coefficient = std::sqrt(sum_torque[d] / n);
    }
    return curves;
}

}  // namespace

Curves curves_at(const PreparedProblem& p, const DesignVector& z) { return curves_of<1>(p, {z})[0]; }

std::array<Curves, 2> curves_at(const PreparedProblem& p, const DesignVector& a, const DesignVector& b) {
    return curves_of<2>(p, {a, b});
}

BalancingResult balance(const PreparedProblem& p, double nu) {
    const DesignSpace& space = p.problem.design;
    const ObjectiveForm form = collapse_objective(p.regressor, nu, Scales::of(p.linkage));
    const Optimum optimum = optimize(form, p.linkage, space);

    BalancingResult r;
    r.nu = nu;
    r.crank_angle_deg.reserve(p.regressor.size());
    for (double phi : p.kinematics.crank_angle) r.crank_angle_deg.push_back(phi * 180.0 / std::numbers::pi);
    r.z_initial = space.initial;
    r.z_balanced = optimum.z;
    auto [initial, balanced] = curves_at(p, space.initial, optimum.z);
    r.initial = std::move(initial);
    r.balanced = std::move(balanced);
    r.objective_initial = objective_of(r.initial, nu);
    r.objective_balanced = objective_of(r.balanced, nu);
    // 100 (1 - balanced / initial) by the summary's one rule (summary.hpp): 0 where both peaks are rounding,
    // NaN where only the initial one is.
    r.reduction_percent = reductions(peak_changes(r.initial.peak, r.balanced.peak, p.linkage));
    r.no_effect = optimum.no_effect;
    r.optimizer = optimum.report;
    return r;
}

BalancingResult balance(const Problem& problem) { return balance(prepare(problem), problem.settings.nu); }

std::vector<ParetoPoint> pareto_front(const PreparedProblem& p, int nu_steps) {
    if (nu_steps < 1) throw std::invalid_argument("pareto_front: at least one value of nu is needed");
    std::vector<ParetoPoint> front;
    const Curves initial = curves_at(p, p.problem.design.initial);
    for (int k = 0; k < nu_steps; ++k) {
        const double nu = nu_steps == 1 ? p.problem.settings.nu : static_cast<double>(k) / (nu_steps - 1);
        const ObjectiveForm form = collapse_objective(p.regressor, nu, Scales::of(p.linkage));
        const Optimum optimum = optimize(form, p.linkage, p.problem.design);
        const Curves balanced = curves_at(p, optimum.z);
        const std::array<Change, 3> changes = peak_changes(initial.peak, balanced.peak, p.linkage);
        front.push_back({nu, objective_of(balanced, nu), balanced.rms_force_coefficient, balanced.rms_torque_coefficient,
                         changes[0], changes[1], changes[2], reductions(changes),
                         std::vector<double>(optimum.z.data(), optimum.z.data() + optimum.z.size())});
    }
    return front;
}

}  // namespace equibal
