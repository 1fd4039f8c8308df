// Issue 7, the optimiser: never worse than z0, the same answer in every unit of length, wide bounds, and a
// certificate that is an absolute test (so that a huge f cannot pass with a huge gradient).
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"

using namespace equibal;

namespace {

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

// The paper's case with every length (and so the design space) multiplied by k.
Problem scaled_paper(double k) {
    Problem p;
    Mechanism& m = p.mechanism;
    m.slider_crank().crank_length *= k;
    m.slider_crank().coupler_length *= k;
    m.slider_crank().crank_pivot *= k;
    m.slider_crank().slider_line_point *= k;
    p.design.initial *= k;
    p.design.lower *= k;
    p.design.upper *= k;
    return p;
}

// The paper's case with every bound `times` coupler lengths away from 0 (radii from 0).
Problem wide_paper(double times) {
    Problem p;
    const double reach = times * p.mechanism.slider_crank().coupler_length;
    p.design.lower << 0.0, -reach, -reach, 0.0, -reach, -reach;
    p.design.upper << reach, reach, reach, reach, reach, reach;
    return p;
}

}  // namespace

TEST_CASE("every length scaled by k = 1e-6 ... 1e6 gives the same scaled optimum and objective", "[robust][optimize]") {
    const BalancingResult reference = balance(Problem{});
    REQUIRE(reference.objective_balanced == Approx(3.34996).epsilon(1e-5));
    for (const double k : {1e-6, 1e-5, 1e-4, 5e-4, 1e-3, 3.7e-2, 1e-1, 10.0, 1e2, 1e3, 1e4, 1e5, 1e6, 0.3, 7.0}) {
        INFO("k = " << k);
        const BalancingResult r = balance(scaled_paper(k));
        CHECK(r.objective_initial == Approx(reference.objective_initial).epsilon(1e-9));
        CHECK(r.objective_balanced == Approx(reference.objective_balanced).epsilon(1e-9));
        for (int i = 0; i < r.z_balanced.size(); ++i) {
            INFO("z(" << i << ")");
            CHECK(r.z_balanced(i) / k == Approx(reference.z_balanced(i)).margin(1e-9).epsilon(1e-8));
        }
        CHECK(starts_with(r.optimizer.global, "certified"));
        CHECK(r.reduction_percent.torque == Approx(reference.reduction_percent.torque).margin(1e-6));
    }
}

TEST_CASE("bounds up to 1e9 coupler lengths find the complete balance outside Table 2's box", "[robust][optimize]") {
    // Issue 7: with the bounds at 1e8 m the optimiser returned f = 5.6e32 against f(z0) = 78, "certified".
    // In a wide enough box the paper's linkage balances completely (f = 0, independent of the optimiser): the
    // coupler's mass at B (r2 = xC2 = yC2 = 0) turns with the crank as one rigid body at constant speed, so
    // the shaking moment vanishes, and the crank's centre at xC1 = -m2 l1 / m1 keeps the centre of mass at O.
    const Mechanism m;
    const double xC1 = -m.slider_crank().coupler_mass * m.slider_crank().crank_length / m.slider_crank().crank_mass, l2 = m.slider_crank().coupler_length;
    REQUIRE(xC1 < Problem{}.design.lower(1));  // outside Table 2's box
    for (const double times : {10.0, 1e3, 1e6, 1e8, 1e9}) {
        INFO("bounds at " << times << " coupler lengths");
        const BalancingResult r = balance(wide_paper(times));
        CHECK(r.objective_balanced <= 1e-20 * r.objective_initial);
        CHECK(starts_with(r.optimizer.global, "certified"));
        CHECK(r.z_balanced(1) == Approx(xC1).epsilon(1e-9));
        for (int i : {2, 4, 5}) CHECK(std::abs(r.z_balanced(i)) <= 1e-9 * l2);
        CHECK(r.z_balanced(3) <= 1e-6 * l2);  // f grows as r2^4 here: r2 is known to the fourth root of rounding
    }
}

TEST_CASE("the result is never worse than z0, however poor the local runs are", "[robust][optimize]") {
    // Starts that go nowhere: a single evaluation each, so every run stops at once.
    const PreparedProblem prepared = prepare(Problem{});
    const Problem& problem = prepared.problem;
    const ObjectiveForm form = collapse_objective(prepared.regressor, problem.settings.nu, Scales::of(prepared.linkage));
    const double f0 = objective(form, prepared.linkage, problem.design.initial);
    for (const double times : {1.0, 1e3, 1e6}) {
        const Problem wide = wide_paper(times);
        const ObjectiveForm wide_form =
            collapse_objective(prepared.regressor, wide.settings.nu, Scales::of(prepared.linkage));
        OptimizeOptions options;
        options.extra_starts = 40;  // Halton starts all over a box of 1e6 coupler lengths
        const Optimum o = optimize(wide_form, prepared.linkage, wide.design, options);
        CHECK(o.objective <= f0);
        CHECK(std::isfinite(o.objective));
    }
}

TEST_CASE("a certificate is never given to a point whose gradient is large in absolute terms", "[robust][optimize]") {
    // A radius on its upper bound: the relaxation does not hold, and the report says which radius and why.
    Problem problem;
    problem.design.upper(3) = 0.1;
    problem.design.initial(3) = 0.05;
    const BalancingResult r = balance(problem);
    CHECK(starts_with(r.optimizer.global, "best of"));
    CHECK(r.optimizer.global.find("r2 is at its upper bound") != std::string::npos);
    CHECK(r.objective_balanced <= r.objective_initial);
}

TEST_CASE("lower = upper for every variable is reported as the only design, not as no effect", "[robust][optimize]") {
    Problem problem;
    problem.design.lower = problem.design.initial;
    problem.design.upper = problem.design.initial;
    const BalancingResult r = balance(problem);
    CHECK(r.optimizer.global.find("lower = upper for every design variable") != std::string::npos);
    CHECK(r.optimizer.global.find("no design variable has an effect") == std::string::npos);
    CHECK(r.objective_balanced == r.objective_initial);
    CHECK(r.z_balanced == problem.design.initial);
}

TEST_CASE("mass and speed scaling leave the optimum unchanged", "[robust][optimize]") {
    const BalancingResult reference = balance(Problem{});
    for (const double k : {1e-12, 1e-3, 1e3, 1e12}) {
        INFO("k = " << k);
        Problem masses;
        masses.mechanism.slider_crank().crank_mass *= k;
        masses.mechanism.slider_crank().coupler_mass *= k;
        Problem speed;
        speed.mechanism.speed_rpm *= k;
        for (const Problem& p : {masses, speed}) {
            const BalancingResult r = balance(p);
            CHECK(r.objective_balanced == Approx(reference.objective_balanced).epsilon(1e-9));
            CHECK(starts_with(r.optimizer.global, "certified"));
        }
    }
}

TEST_CASE("a sweep over nu in the widest box is balanced at every nu", "[robust][optimize]") {
    // Issue 7: with the bounds at 1e8 m only nu = 0.5 failed (f = 5.6e32, reductions of -1.7e18 %).
    const std::vector<ParetoPoint> front = pareto_front(prepare(wide_paper(2.5e8)), 5);
    REQUIRE(front.size() == 5);
    for (const ParetoPoint& p : front) {
        INFO("nu = " << p.nu);
        CHECK(p.objective < 1e-20);  // f(z0) = 78 at nu = 0.5; complete balance is in the box
        CHECK(p.reduction_percent.force_x >= 0.0);
        CHECK(p.reduction_percent.torque >= 0.0);
    }
}
