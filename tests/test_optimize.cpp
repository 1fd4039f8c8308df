// The optimum of Eq. 8 in Table 2's box: the paper's numbers, first-order optimality checked here from the
// gradient, no random feasible point below it, the variables without effect, and the nu trade-off.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "newton_euler.hpp"
#include "support.hpp"

using equibal::BalancingResult;
using equibal::DesignSpace;
using equibal::DesignVector;
using equibal::Mechanism;
using equibal::PreparedProblem;
using equibal::Problem;

namespace {

const PreparedProblem& paper() {
    static const PreparedProblem prepared = equibal::prepare(Problem{});
    return prepared;
}

const BalancingResult& paper_result() {
    static const BalancingResult result = equibal::balance(Problem{});
    return result;
}

// An in-line-breaking heavy slider: 4 kg against 3 kg of links, on a line 0.03 m off O, tilted by 10 deg.
Problem heavy_offset_problem() {
    Problem p;
    Mechanism& m = p.mechanism;
    m.name = "heavy offset";
    m.slider_crank().crank_length = 0.1;
    m.slider_crank().coupler_length = 0.35;
    m.speed_rpm = 1500.0;
    m.slider_crank().crank_mass = 1.2;
    m.slider_crank().coupler_mass = 1.8;
    m.slider_crank().slider_mass = 4.0;
    m.slider_crank().crank_pivot = {0.02, 0.01};
    const double tilt = 10.0 * std::numbers::pi / 180.0;
    m.slider_crank().slider_line_direction = {std::cos(tilt), std::sin(tilt)};
    m.slider_crank().slider_line_point = m.slider_crank().crank_pivot + 0.03 * equibal::rotate90(m.slider_crank().slide_unit());
    p.design.initial << 0.04, 0.05, 0.0, 0.1, 0.175, 0.0;
    p.design.lower << 0.0, -0.1, -0.1, 0.0, -0.35, -0.35;
    p.design.upper << 0.3, 0.1, 0.1, 0.5, 0.35, 0.35;
    return p;
}

bool contains(const std::vector<int>& v, int i) { return std::find(v.begin(), v.end(), i) != v.end(); }

// First-order optimality in the box, from the gradient: a free variable strictly inside has a zero derivative,
// one on its lower bound a non-negative one, one on its upper bound a non-positive one. Each derivative is
// measured as the change of f over the variable's whole range, against f at the start.
void check_kkt(const equibal::ObjectiveForm& form, const equibal::LinkageModel& m, const DesignSpace& space,
               const DesignVector& z, const std::vector<int>& no_effect, double f_scale, double tolerance) {
    DesignVector gradient;
    equibal::objective(form, m, z, &gradient);
    for (int i = 0; i < z.size(); ++i) {
        INFO("z(" << i << ") = " << z(i) << ", df/dz = " << gradient(i));
        const double span = space.upper(i) - space.lower(i);
        const double g = gradient(i) * span / f_scale;
        CHECK(z(i) >= space.lower(i));
        CHECK(z(i) <= space.upper(i));
        if (contains(no_effect, i)) {
            CHECK(std::abs(g) <= 1e-9);
            continue;
        }
        const bool at_lower = z(i) <= space.lower(i) + 1e-9 * span, at_upper = z(i) >= space.upper(i) - 1e-9 * span;
        if (at_lower) CHECK(g >= -tolerance);
        else if (at_upper) CHECK(g <= tolerance);
        else CHECK(std::abs(g) <= tolerance);
    }
}

}  // namespace

TEST_CASE("balance(Problem{}) reproduces Table 2's optimum and the paper's reductions", "[optimize][paper]") {
    const BalancingResult& r = paper_result();
    const DesignVector& z = r.z_balanced;
    INFO("z* = " << z.transpose());
    CHECK(z(1) == Approx(-0.25).margin(1e-6));
    CHECK(z(2) == Approx(0.0).margin(1e-6));
    CHECK(z(5) == Approx(0.0).margin(1e-6));
    CHECK(z(3) == Approx(0.189068).margin(2e-5));
    CHECK(z(4) == Approx(0.134781).margin(2e-5));
    CHECK(r.reduction_percent.torque >= 99.98);
    CHECK(r.reduction_percent.force_x == Approx(65.93).margin(0.02));
    CHECK(r.reduction_percent.force_y == Approx(98.70).margin(0.02));
    CHECK(r.objective_initial == Approx(78.031).margin(5e-4));
    CHECK(r.objective_balanced == Approx(3.34996).margin(1e-5));
    // r1 does not matter at constant crank speed; it keeps its initial value.
    CHECK(r.no_effect == std::vector<int>{0});
    CHECK(z(0) == r.z_initial(0));
    CHECK(r.z_initial == Problem{}.design.initial);
    // The optimizer's value (the collapsed form) and the one summed over the balanced curves agree.
    CHECK(r.optimizer.objective == Approx(r.objective_balanced).epsilon(1e-10));
    CHECK(r.crank_angle_deg.size() == 361);
    CHECK(r.crank_angle_deg.front() == 0.0);
    CHECK(r.crank_angle_deg.back() == Approx(360.0).epsilon(1e-14));
}

TEST_CASE("the reported reductions and peaks follow from the curves", "[optimize]") {
    const BalancingResult& r = paper_result();
    for (const equibal::Curves* c : {&r.initial, &r.balanced}) {
        REQUIRE(c->torque.size() == 361);
        CHECK(c->peak.torque == equibal::test::peak_of(c->torque));
        CHECK(c->peak.force_x == equibal::test::peak_of(c->force_x));
        CHECK(c->peak.force_y == equibal::test::peak_of(c->force_y));
        double sum4 = 0.0, sum5 = 0.0;
        for (const auto& d : c->coefficients) {
            sum4 += d.Pi4 * d.Pi4;
            sum5 += d.Pi5 * d.Pi5;
        }
        CHECK(c->rms_force_coefficient == Approx(std::sqrt(sum4 / 361)).epsilon(1e-14));
        CHECK(c->rms_torque_coefficient == Approx(std::sqrt(sum5 / 361)).epsilon(1e-14));
    }
    CHECK(r.reduction_percent.torque == Approx(100.0 * (1.0 - r.balanced.peak.torque / r.initial.peak.torque)));
    CHECK(r.reduction_percent.force_x == Approx(100.0 * (1.0 - r.balanced.peak.force_x / r.initial.peak.force_x)));
    CHECK(r.reduction_percent.force_y == Approx(100.0 * (1.0 - r.balanced.peak.force_y / r.initial.peak.force_y)));
    // The balanced curves are those of the direct path at z*.
    const Mechanism& m = paper().problem.mechanism;
    for (int j = 0; j < 361; j += 15) {
        const equibal::Loads direct = equibal::loads_direct(paper().linkage, paper().kinematics, j, r.z_balanced);
        CHECK(r.balanced.torque[j] == Approx(direct.shaking(0)).margin(1e-10 * r.initial.peak.torque));
        CHECK(r.balanced.force_x[j] == Approx(direct.shaking(1)).margin(1e-10 * r.initial.peak.force_x));
        CHECK(r.balanced.force_y[j] == Approx(direct.shaking(2)).margin(1e-10 * r.initial.peak.force_y));
        CHECK(r.balanced.motor_torque[j] == Approx(direct.motor_torque).margin(1e-10 * r.initial.peak.torque));
    }
}

TEST_CASE("the paper's optimum is a KKT point of Eq. 8 in the box", "[optimize][paper]") {
    const BalancingResult& r = paper_result();
    const Problem& problem = paper().problem;
    const auto form = equibal::collapse_objective(paper().regressor, 0.5, equibal::Scales::of(paper().linkage));
    check_kkt(form, paper().linkage, problem.design, r.z_balanced, r.no_effect, r.objective_initial, 1e-8);
    // xC1 rests on its lower bound, pushed there by the objective.
    DesignVector gradient;
    equibal::objective(form, paper().linkage, r.z_balanced, &gradient);
    CHECK(gradient(1) > 0.0);
    // The optimizer's own report of the projected gradient agrees with what is seen here.
    std::vector<int> free;
    for (int i = 0; i < 6; ++i)
        if (!contains(r.no_effect, i)) free.push_back(i);
    CHECK(r.optimizer.projected_gradient_norm ==
          Approx(equibal::projected_gradient_norm(gradient, r.z_balanced, problem.design, free)).margin(1e-12));
    CHECK(r.optimizer.projected_gradient_norm <= 1e-6 * gradient.lpNorm<Eigen::Infinity>() + 1e-9);

    // projected_gradient_norm drops the components that push against an active bound.
    {
        DesignSpace space;
        DesignVector zb = space.initial, g(6);
        g << 1.0, 2.0, -3.0, 4.0, -5.0, 6.0;
        const std::vector<int> all = {0, 1, 2, 3, 4, 5};
        CHECK(equibal::projected_gradient_norm(g, zb, space, all) == Approx(g.norm()).epsilon(1e-15));
        zb(1) = space.lower(1);  // g > 0 on a lower bound: a descent step would leave the box
        zb(2) = space.upper(2);  // g < 0 on an upper bound: likewise
        zb(4) = space.lower(4);  // g < 0 on a lower bound: descent goes inwards, it counts
        const double expected = std::sqrt(1.0 + 16.0 + 25.0 + 36.0);
        CHECK(equibal::projected_gradient_norm(g, zb, space, all) == Approx(expected).epsilon(1e-15));
        CHECK(equibal::projected_gradient_norm(g, zb, space, {0, 5}) == Approx(std::sqrt(37.0)).epsilon(1e-15));
    }
}

TEST_CASE("no random feasible design beats the paper's optimum", "[optimize][paper]") {
    const BalancingResult& r = paper_result();
    const Problem& problem = paper().problem;
    const auto form = equibal::collapse_objective(paper().regressor, 0.5, equibal::Scales::of(paper().linkage));
    std::mt19937 rng(51);
    double best = std::numeric_limits<double>::infinity();
    for (int sample = 0; sample < 2000; ++sample) {
        const DesignVector z = equibal::test::random_design(rng, problem.design);
        best = std::min(best, equibal::objective(form, paper().linkage, z));
    }
    INFO("best sample " << best << ", optimum " << r.objective_balanced);
    CHECK(best >= r.objective_balanced * (1.0 - 1e-12));
    // Nor does any small step off the optimum that stays in the box.
    for (int sample = 0; sample < 500; ++sample) {
        DesignVector z = r.z_balanced;
        for (int i = 0; i < 6; ++i) {
            const double span = problem.design.upper(i) - problem.design.lower(i);
            z(i) = std::clamp(z(i) + std::uniform_real_distribution<double>(-1e-3, 1e-3)(rng) * span,
                              problem.design.lower(i), problem.design.upper(i));
        }
        CHECK(equibal::objective(form, paper().linkage, z) >= r.objective_balanced * (1.0 - 1e-12));
    }
}

TEST_CASE("with nu = 0 neither radius has an effect and both keep their initial values", "[optimize]") {
    const BalancingResult r = equibal::balance(paper(), 0.0);
    CHECK(contains(r.no_effect, 0));
    CHECK(contains(r.no_effect, 3));
    CHECK(r.z_balanced(0) == r.z_initial(0));
    CHECK(r.z_balanced(3) == r.z_initial(3));
    // The radii enter only pi_3, which moves no force: check it on the direct path too.
    const Mechanism& m = paper().problem.mechanism;
    DesignVector other = r.z_balanced;
    other(0) = 0.7;
    other(3) = 0.01;
    const equibal::LinkageModel& lm = paper().linkage;
    for (int j = 0; j < 361; j += 20) {
        const equibal::Screw a = equibal::loads_direct(lm, paper().kinematics, j, r.z_balanced).shaking;
        const equibal::Screw b = equibal::loads_direct(lm, paper().kinematics, j, other).shaking;
        CHECK_THAT(equibal::Vector2d(b.tail<2>()), equibal::test::AllClose(equibal::Vector2d(a.tail<2>()), 1e-9));
    }
    // The force-only optimum is a KKT point of its own objective.
    const auto form = equibal::collapse_objective(paper().regressor, 0.0, equibal::Scales::of(lm));
    check_kkt(form, lm, paper().problem.design, r.z_balanced, r.no_effect, r.objective_initial, 1e-8);
    CHECK(r.objective_balanced <= r.objective_initial);
    // With nu = 0.5 the coupler's radius matters.
    CHECK(!contains(paper_result().no_effect, 3));

    // variables_without_effect reads the zero columns of the collapsed form. In the paper's case (O at the
    // origin, constant speed) the crank's centripetal inertia passes through O, so with nu = 1 (moment only)
    // none of the crank's variables matters; with nu = 0 (force only) no radius does.
    const auto scales = equibal::Scales::of(lm);
    CHECK(equibal::variables_without_effect(equibal::collapse_objective(paper().regressor, 0.5, scales), lm) ==
          std::vector<int>{0});
    CHECK(equibal::variables_without_effect(equibal::collapse_objective(paper().regressor, 1.0, scales), lm) ==
          std::vector<int>{0, 1, 2});
    const auto none = equibal::variables_without_effect(equibal::collapse_objective(paper().regressor, 0.0, scales), lm);
    CHECK(none == std::vector<int>{0, 3});
}

TEST_CASE("the triangle's orientation does not change the optimum", "[optimize]") {
    const BalancingResult& reference = paper_result();
    Problem turned;
    turned.mechanism.triangle_orientation = 1.1;
    const BalancingResult r = equibal::balance(turned);
    CHECK_THAT(r.z_balanced, equibal::test::AllClose(reference.z_balanced, 1e-9));
    CHECK(r.objective_balanced == Approx(reference.objective_balanced).epsilon(1e-12));
    // The point masses do turn: evaluate Eq. 8 at z* through them, at several orientations.
    const auto& k = paper().kinematics;
    for (double g : {0.0, 0.5, 1.1, 2.9}) {
        Mechanism m = turned.mechanism;
        m.triangle_orientation = g;
        const equibal::LinkageModel lm = equibal::linkage_model(m);
        std::vector<equibal::Screw> shaking;
        for (int j = 0; j < k.size(); ++j)
            shaking.push_back(equibal::loads_direct(lm, k, j, reference.z_balanced).shaking);
        CHECK(equibal::objective_from_shaking(shaking, paper().kinematics.characteristic_length, 0.5, equibal::Scales::of(lm)) ==
              Approx(reference.objective_balanced).epsilon(1e-10));
    }
}

TEST_CASE("the Pareto front trades force against moment monotonically as nu goes from 0 to 1", "[optimize]") {
    const std::vector<equibal::ParetoPoint> front = equibal::pareto_front(paper(), 6);
    REQUIRE(front.size() == 6);
    for (std::size_t i = 0; i < front.size(); ++i) {
        INFO("point " << i << ": nu " << front[i].nu << ", rms Pi4 " << front[i].rms_force_coefficient << ", rms Pi5 "
                      << front[i].rms_torque_coefficient);
        CHECK(front[i].nu == Approx(0.2 * static_cast<double>(i)).margin(1e-15));
        if (i == 0) continue;
        CHECK(front[i].rms_force_coefficient >= front[i - 1].rms_force_coefficient - 1e-9);
        CHECK(front[i].rms_torque_coefficient <= front[i - 1].rms_torque_coefficient + 1e-9);
    }
    CHECK(front.front().nu == 0.0);
    CHECK(front.back().nu == 1.0);
    // The point at nu = 0.5 is not on the grid; nu = 0.4 and 0.6 bracket the paper's optimum's coefficients.
    const equibal::Curves at_optimum = equibal::curves_at(paper(), paper_result().z_balanced);
    CHECK(at_optimum.rms_force_coefficient >= front[2].rms_force_coefficient - 1e-9);
    CHECK(at_optimum.rms_force_coefficient <= front[3].rms_force_coefficient + 1e-9);
    // Each point's objective is Eq. 8 at its own nu and z.
    for (const auto& p : front) {
        const auto form = equibal::collapse_objective(paper().regressor, p.nu, equibal::Scales::of(paper().linkage));
        // (a perfect moment balance at nu = 1 leaves f = 0, where the collapsed form only resolves rounding)
        CHECK(p.objective == Approx(equibal::objective(form, paper().linkage, Eigen::Map<const Eigen::VectorXd>(p.z.data(), static_cast<Eigen::Index>(p.z.size()))))
                                 .epsilon(1e-10)
                                 .margin(1e-12 * paper_result().objective_initial));
        CHECK(p.objective >= 0.0);
    }
}

TEST_CASE("a heavy slider on an offset, tilted line still balances within the bounds", "[optimize]") {
    const Problem problem = heavy_offset_problem();
    const PreparedProblem prepared = equibal::prepare(problem);
    const BalancingResult r = equibal::balance(prepared, problem.settings.nu);
    INFO("z* = " << r.z_balanced.transpose() << ", f0 " << r.objective_initial << ", f* " << r.objective_balanced);
    CHECK(r.objective_balanced <= r.objective_initial);
    CHECK(r.objective_balanced < 0.9 * r.objective_initial);
    CHECK((r.z_balanced.array() >= problem.design.lower.array()).all());
    CHECK((r.z_balanced.array() <= problem.design.upper.array()).all());
    const auto form = equibal::collapse_objective(prepared.regressor, problem.settings.nu, equibal::Scales::of(prepared.linkage));
    CHECK(r.objective_balanced == Approx(equibal::objective(form, prepared.linkage, r.z_balanced)).epsilon(1e-12));
    check_kkt(form, prepared.linkage, problem.design, r.z_balanced, r.no_effect, r.objective_initial, 1e-8);
    // No random feasible point does better.
    std::mt19937 rng(52);
    for (int sample = 0; sample < 1000; ++sample)
        CHECK(equibal::objective(form, prepared.linkage, equibal::test::random_design(rng, problem.design)) >=
              r.objective_balanced * (1.0 - 1e-12));
}
