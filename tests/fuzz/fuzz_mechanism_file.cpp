// libFuzzer target: the mechanism-file parser, and the solver on whatever it accepts.
// Properties checked on every input (a violation aborts, which libFuzzer reports with the input):
// - parse_problem either returns a Problem or throws io::InputError with a one-line message; nothing else;
// - an accepted problem is within the documented ranges (l2 - l1 - e >= kDeadPointMargin l2, bounds ordered,
//   every number finite), and balancing it (on a few states, for speed) gives finite results never worse
//   than z0: "every accepted input is computed exactly or refused" (issue 7).
// Build and run: README, "Robustness".
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/balance.hpp"
#include "io/mechanism_file.hpp"

namespace {

void require(bool condition, const char* what) {
    if (condition) return;
    std::fprintf(stderr, "fuzz property violated: %s\n", what);
    std::abort();
}

void check_accepted(equibal::Problem problem) {
    using namespace equibal;
    const Mechanism& mechanism = problem.mechanism;
    if (mechanism.is_four_bar()) {
        const FourBar& f = mechanism.four_bar();
        require(f.crank_length > 0.0 && f.coupler_length > 0.0 && f.rocker_length > 0.0, "positive lengths");
        require(mobility(f) == FourBarMobility::CrankTurns, "a crank that turns fully");
        require(toggle_margin(f) >= 0.99 * io::kToggleMargin, "toggle margin");
    } else {
        const SliderCrank& m = mechanism.slider_crank();
        require(m.crank_length > 0.0 && m.coupler_length > 0.0, "positive lengths");
        const double e = std::abs(cross(m.slide_unit(), m.crank_pivot - m.slider_line_point));
        require(m.coupler_length - m.crank_length - e >= 0.99 * io::kDeadPointMargin * m.coupler_length,
                "dead-point margin");
    }
    require(problem.design.initial.size() == design_size(mechanism), "one design variable per entry of z");
    require((problem.design.lower.array() <= problem.design.initial.array()).all() &&
                (problem.design.initial.array() <= problem.design.upper.array()).all(),
            "z0 within the bounds");
    require(problem.settings.nu >= 0.0 && problem.settings.nu <= 1.0, "nu in [0, 1]");
    require(io::is_plain_file_name(mechanism.name), "a plain name");

    problem.settings.states = std::min(problem.settings.states, 9);  // the solver's cost grows with the states
    const BalancingResult r = balance(problem);
    require(std::isfinite(r.objective_initial) && std::isfinite(r.objective_balanced), "finite objectives");
    require(r.objective_balanced <= r.objective_initial, "never worse than z0");
    require(r.z_balanced.allFinite(), "a finite design");
    for (const Curves* c : {&r.initial, &r.balanced}) {
        require(std::isfinite(c->peak.torque) && std::isfinite(c->peak.force_x) && std::isfinite(c->peak.force_y),
                "finite peaks");
        for (std::size_t j = 0; j < c->torque.size(); ++j)
            require(std::isfinite(c->torque[j]) && std::isfinite(c->force_x[j]) && std::isfinite(c->force_y[j]) &&
                        std::isfinite(c->motor_torque[j]),
                    "finite curves");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    equibal::Problem problem;
    try {
        problem = equibal::io::parse_problem(text, "fuzz.toml");
    } catch (const equibal::io::InputError& e) {
        const std::string message = e.what();
        require(!message.empty() && message.find('\n') == std::string::npos && message.find('\r') == std::string::npos,
                "one-line message");
        return 0;
    }
    check_accepted(problem);
    return 0;
}
