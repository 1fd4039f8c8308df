// The optimizer's global-optimality certificate and its fall-back multi-start, against random sampling.
#include <cmath>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "core/balance.hpp"

using namespace equibal;

namespace {

// The smallest objective of `samples` uniform random designs in the box.
double best_random_objective(const Problem& problem, int samples) {
    const PreparedProblem prepared = prepare(problem);
    const ObjectiveForm form =
        collapse_objective(prepared.regressor, problem.settings.nu, Scales::of(prepared.linkage));
    std::mt19937 rng(12345);
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < samples; ++k) {
        DesignVector z(problem.design.initial.size());
        for (int i = 0; i < z.size(); ++i)
            z(i) = std::uniform_real_distribution<double>(problem.design.lower(i), problem.design.upper(i))(rng);
        best = std::min(best, objective(form, prepared.linkage, z));
    }
    return best;
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

}  // namespace

TEST_CASE("the paper's optimum is certified global from a single run", "[optimize][global]") {
    const BalancingResult r = balance(Problem{});
    CHECK(starts_with(r.optimizer.global, "certified"));
    CHECK(r.optimizer.starts == 1);
    CHECK(r.objective_balanced <= best_random_objective(Problem{}, 5000));
}

TEST_CASE("a radius pressed on its upper bound makes the optimizer search the box", "[optimize][global]") {
    Problem problem;
    problem.design.upper(3) = 0.1;    // r2 below its unconstrained optimum 0.189
    problem.design.initial(3) = 0.05;
    const BalancingResult r = balance(problem);
    CHECK(starts_with(r.optimizer.global, "best of"));
    CHECK(r.optimizer.starts > 1);
    CHECK(r.z_balanced(3) == Approx(0.1).margin(1e-9));
    // Nothing in the box does better, and the result is within the bounds.
    CHECK(r.objective_balanced <= best_random_objective(problem, 5000) + 1e-12);
    for (int i = 0; i < r.z_balanced.size(); ++i) {
        CHECK(r.z_balanced(i) >= problem.design.lower(i));
        CHECK(r.z_balanced(i) <= problem.design.upper(i));
    }
    CHECK(r.optimizer.projected_gradient_norm < 1e-6);
}

TEST_CASE("force-only balancing is convex once the radii drop out, and is certified", "[optimize][global]") {
    Problem problem;
    problem.settings.nu = 0.0;
    const BalancingResult r = balance(problem);
    CHECK(starts_with(r.optimizer.global, "certified"));
    CHECK(r.objective_balanced <= best_random_objective(problem, 5000));
}

TEST_CASE("the reported objectives are Eq. 8 summed over the curves and never negative", "[objective]") {
    Problem problem;
    problem.settings.nu = 1.0;  // the moment can be balanced exactly: f* is zero to rounding
    const BalancingResult r = balance(problem);
    CHECK(r.objective_balanced >= 0.0);
    CHECK(r.objective_balanced < 1e-12);
    CHECK(r.objective_initial > 1.0);
}

TEST_CASE("a peak at rounding level has nothing to reduce and reports 0 %", "[balance]") {
    Problem problem;
    problem.settings.states = 3;  // 0, 180 and 360 degrees: no shaking torque, no y-force at any state
    const BalancingResult r = balance(problem);
    CHECK(r.initial.peak.torque < 1e-9);
    CHECK(r.reduction_percent.torque == 0.0);
    CHECK(r.reduction_percent.force_y == 0.0);
    // The x-force is real, and its reduction follows from the peaks.
    CHECK(r.reduction_percent.force_x ==
          Approx(100.0 * (1.0 - r.balanced.peak.force_x / r.initial.peak.force_x)).epsilon(1e-12));
}

TEST_CASE("an optimum that is one of a family says so, and a unique one does not", "[optimize][global]") {
    // nu = 1: any coupler with r2^2 = xC2 (l2 - xC2), yC2 = 0 cancels the moment exactly (masses at B and C).
    Problem moment_only;
    moment_only.settings.nu = 1.0;
    const BalancingResult family = balance(moment_only);
    CHECK(family.optimizer.flat_directions >= 1);
    CHECK(starts_with(family.optimizer.global, "certified"));
    const double r2 = family.z_balanced(3), x2 = family.z_balanced(4), l2 = moment_only.mechanism.slider_crank().coupler_length;
    CHECK(r2 * r2 == Approx(x2 * (l2 - x2)).epsilon(1e-6));

    CHECK(balance(Problem{}).optimizer.flat_directions == 0);
}

TEST_CASE("a mechanism that can be balanced completely is certified at f = 0", "[optimize][global]") {
    // Equal link masses, no slider: the crank's centre at -l1 balances the coupler's mass put at B.
    Problem problem;
    problem.mechanism.slider_crank().coupler_length = 0.26;
    problem.mechanism.slider_crank().crank_mass = 1.0;
    problem.mechanism.slider_crank().coupler_mass = 1.0;
    problem.design.initial << 0.1, 0.1, 0.0, 0.1, 0.1, 0.0;
    problem.design.upper << 0.7, 0.25, 0.25, 0.6, 0.4, 0.4;
    const BalancingResult r = balance(problem);
    CHECK(r.objective_balanced < 1e-12 * r.objective_initial);
    CHECK(starts_with(r.optimizer.global, "certified: f is zero"));
    CHECK(r.z_balanced(1) == Approx(-0.25).margin(1e-9));  // xC1 at its bound
    CHECK(r.z_balanced(3) < 1e-6);                          // the coupler's mass at B: r2 = 0, xC2 = 0
    CHECK(std::abs(r.z_balanced(4)) < 1e-6);
}
