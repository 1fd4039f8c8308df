// The four-bar through the linkage model, against references that share no code with the solver: Newton-Euler
// link by link (tests/four_bar_reference.hpp) for every series results.json writes, Eq. 8 written out for the
// objective, Berkof and Lowen's complete force balance for the optimum at nu = 0, random designs for the
// certificate, and the input's refusals of linkages whose crank cannot turn.
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "core/model.hpp"
#include "four_bar_reference.hpp"
#include "io/mechanism_file.hpp"
#include "io/results.hpp"

using equibal::DesignSpace;
using equibal::DesignVector;
using equibal::FourBar;
using equibal::Problem;
using equibal::Vector2d;
using json = nlohmann::json;
namespace ref = equibal::test::four_bar;

namespace {

struct Case {
    std::string name;
    FourBar linkage;
    double rpm = 300.0;
    double orientation = 0.0;
};

FourBar crank_rocker(equibal::Assembly assembly) {
    FourBar f;  // O (0, 0), D (0.3, 0), l = 0.08, 0.28, 0.2: examples/four_bar.toml
    f.assembly = assembly;
    return f;
}

// A drag link (the ground link shortest: every moving link turns fully), and a crank-rocker with its
// pivots off the axes, its masses uneven and its triangles turned.
std::vector<Case> cases() {
    FourBar drag;
    drag.crank_pivot = {0.0, 0.0};
    drag.rocker_pivot = {0.1, 0.0};
    drag.crank_length = 0.3;
    drag.coupler_length = 0.35;
    drag.rocker_length = 0.32;
    drag.crank_mass = 1.1;
    drag.coupler_mass = 0.9;
    drag.rocker_mass = 1.3;
    FourBar offset;
    offset.crank_pivot = {0.05, -0.02};
    offset.rocker_pivot = {0.27, 0.11};
    offset.crank_length = 0.07;
    offset.coupler_length = 0.3;
    offset.rocker_length = 0.22;
    offset.crank_mass = 0.4;
    offset.coupler_mass = 2.2;
    offset.rocker_mass = 0.7;
    return {{"crank-rocker, open", crank_rocker(equibal::Assembly::Open)},
            {"crank-rocker, crossed", crank_rocker(equibal::Assembly::Crossed), 450.0},
            {"drag link", drag, 120.0},
            {"offset crank-rocker", offset, 700.0, 0.7}};
}

// The example's design space, scaled to any four-bar: centres within one link length of the first joint,
// radii up to the link's length, z0 a uniform bar.
DesignSpace bar_space(const FourBar& f) {
    DesignSpace space;
    const double lengths[] = {f.crank_length, f.coupler_length, f.rocker_length};
    space.initial.resize(9);
    space.lower.resize(9);
    space.upper.resize(9);
    for (int i = 0; i < 3; ++i) {
        const double l = lengths[i];
        space.initial.segment<3>(3 * i) << l / std::sqrt(12.0), 0.5 * l, 0.0;
        space.lower.segment<3>(3 * i) << 0.0, -l, -l;
        space.upper.segment<3>(3 * i) << l, l, l;
    }
    return space;
}

Problem problem_of(const Case& c, double nu = 0.5) {
    Problem p;
    p.mechanism.name = "four_bar";
    p.mechanism.linkage = c.linkage;
    p.mechanism.speed_rpm = c.rpm;
    p.mechanism.triangle_orientation = c.orientation;
    p.design = bar_space(c.linkage);
    p.settings.nu = nu;
    return p;
}

ref::Geometry geometry_of(const FourBar& f) {
    return {f.crank_pivot, f.rocker_pivot, f.crank_length, f.coupler_length, f.rocker_length,
            f.assembly == equibal::Assembly::Open};
}

std::array<ref::Link, 3> links_of(const FourBar& f, const std::vector<double>& z) {
    const double masses[] = {f.crank_mass, f.coupler_mass, f.rocker_mass};
    std::array<ref::Link, 3> links;
    for (int i = 0; i < 3; ++i) links[i] = {masses[i], z[3 * i], z[3 * i + 1], z[3 * i + 2]};
    return links;
}

double peak(const std::vector<double>& v) {
    double p = 0.0;
    for (double x : v) p = std::max(p, std::abs(x));
    return p;
}

// Every state of `written` equals `reference` to 1e-9 of the reference's largest value, or of `floor` where
// the series vanishes (a balanced design's loads can be zero to rounding).
void check_series(const std::string& label, const json& written, const std::vector<double>& reference, double floor) {
    INFO(label);
    REQUIRE(written.size() == reference.size());
    const double tolerance = 1e-9 * std::max(peak(reference), floor);
    for (std::size_t j = 0; j < reference.size(); ++j) {
        INFO("state " << j);
        CHECK(std::abs(written[j].get<double>() - reference[j]) <= tolerance);
    }
}

}  // namespace

TEST_CASE("every series results.json writes for a four-bar equals Newton-Euler link by link", "[four-bar]") {
    for (const Case& c : cases()) {
        INFO(c.name);
        const Problem problem = problem_of(c);
        const equibal::PreparedProblem prepared = equibal::prepare(problem);
        const equibal::Solution solution = equibal::describe(prepared, equibal::balance(prepared, problem.settings.nu));
        const json j = json::parse(equibal::io::results_json(solution));
        REQUIRE(j["linkage"] == "four-bar");
        const ref::Geometry g = geometry_of(c.linkage);
        const double omega = c.rpm * std::numbers::pi / 30.0;
        const std::vector<double> angles = j["curves"]["crank_angle_deg"].get<std::vector<double>>();
        for (const char* design : {"initial", "balanced"}) {
            INFO(design);
            const std::array<ref::Link, 3> links = links_of(c.linkage, j[design]["z"].get<std::vector<double>>());
            std::vector<ref::State> states;
            for (double deg : angles) states.push_back(ref::solve(g, links, omega, deg * std::numbers::pi / 180.0));
            auto series = [&](auto of) {
                std::vector<double> out;
                for (const ref::State& s : states) out.push_back(of(s));
                return out;
            };
            // The sizes of a force and a moment in this problem: the floor of each series' tolerance.
            const double M = c.linkage.crank_mass + c.linkage.coupler_mass + c.linkage.rocker_mass;
            const double L = std::max({g.l1, g.l2, g.l3}), F = M * L * omega * omega, T = F * L;
            auto check_force = [&](const std::string& label, const json& w, const std::vector<double>& r) {
                check_series(label, w, r, 1e-3 * F);
            };
            auto check_moment = [&](const std::string& label, const json& w, const std::vector<double>& r) {
                check_series(label, w, r, 1e-3 * T);
            };
            const json& curves = j["curves"][design];
            check_moment("torque", curves["torque"], series([](const ref::State& s) { return s.shaking(0); }));
            check_force("force x", curves["force_x"], series([](const ref::State& s) { return s.shaking(1); }));
            check_force("force y", curves["force_y"], series([](const ref::State& s) { return s.shaking(2); }));
            check_moment("motor", curves["motor_torque"], series([](const ref::State& s) { return s.motor_torque; }));
            const json& joints = curves["joints"];
            REQUIRE(joints.size() == 5);
            for (int axis = 0; axis < 2; ++axis) {
                const char* component = axis == 0 ? "fx" : "fy";
                check_force(std::string("O ") + component, joints["O"][component], series([&](const ref::State& s) { return s.fO(axis); }));
                check_force(std::string("B ") + component, joints["B"][component], series([&](const ref::State& s) { return s.fB(axis); }));
                check_force(std::string("C ") + component, joints["C"][component], series([&](const ref::State& s) { return s.fC(axis); }));
                check_force(std::string("D ") + component, joints["D"][component], series([&](const ref::State& s) { return s.fD(axis); }));
            }
            check_moment("M", joints["M"]["torque"], series([](const ref::State& s) { return s.motor_torque; }));
            // The joints' positions, and the kinematic groups: the rocker's and the coupler's rates over omega.
            for (std::size_t k = 0; k < states.size(); ++k) {
                INFO("state " << k);
                const json& B = j["geometry"]["joints"]["B"][k];
                const json& C = j["geometry"]["joints"]["C"][k];
                CHECK(std::hypot(B[0].get<double>() - states[k].B.x(), B[1].get<double>() - states[k].B.y()) <= 1e-12);
                CHECK(std::hypot(C[0].get<double>() - states[k].C.x(), C[1].get<double>() - states[k].C.y()) <= 1e-12);
            }
            const json& groups = j["curves"]["dimensionless"];
            check_series("Pi1", groups["Pi1"], series([&](const ref::State& s) { return s.w3 / omega; }), 0.0);
            check_series("Pi2", groups["Pi2"], series([&](const ref::State& s) { return s.al3 / (omega * omega); }), 0.0);
            check_series("Pi3", groups["Pi3"], series([&](const ref::State& s) { return s.al2 / (omega * omega); }), 0.0);
            // The whole centre of mass, from the reference's link centres.
            for (std::size_t k = 0; k < states.size(); k += 10) {
                Vector2d G = Vector2d::Zero();
                for (int i = 0; i < 3; ++i) G += links[i].mass * states[k].G[i] / M;
                const json& written = j["geometry"][design]["centre_of_mass"][k];
                CHECK(std::hypot(written[0].get<double>() - G.x(), written[1].get<double>() - G.y()) <= 1e-12);
            }
        }
        // Three triangles of three point masses, and the geometry of all four joints.
        CHECK(j["geometry"]["initial"]["point_masses"].size() == 9);
        CHECK(j["geometry"]["joints"].size() == 4);
    }
}

TEST_CASE("a four-bar's objective at z0 is Eq. 8 over the reference's shaking screws, x = |OD|", "[four-bar]") {
    for (const Case& c : cases()) {
        INFO(c.name);
        for (double nu : {0.0, 0.5, 1.0}) {
            INFO("nu " << nu);
            const Problem problem = problem_of(c, nu);
            const equibal::BalancingResult r = equibal::balance(problem);
            const ref::Geometry g = geometry_of(c.linkage);
            const std::vector<double> z0(problem.design.initial.data(), problem.design.initial.data() + 9);
            const std::array<ref::Link, 3> links = links_of(c.linkage, z0);
            const double omega = c.rpm * std::numbers::pi / 30.0, x = (g.D - g.O).norm();
            const double M = c.linkage.crank_mass + c.linkage.coupler_mass + c.linkage.rocker_mass;
            double f = 0.0;
            for (int k = 0; k < problem.settings.states; ++k) {
                const ref::State s = ref::solve(g, links, omega, 2.0 * std::numbers::pi * k / (problem.settings.states - 1));
                const double Pi4 = s.shaking.tail<2>().norm() / (M * x * omega * omega);
                const double Pi5 = s.shaking(0) / (M * x * x * omega * omega);
                f += (1.0 - nu) * Pi4 * Pi4 + nu * Pi5 * Pi5;
            }
            CHECK(r.objective_initial == Approx(f).epsilon(1e-9));
            CHECK(r.objective_balanced <= r.objective_initial);
        }
    }
}

TEST_CASE("Berkof and Lowen's conditions balance the four-bar's shaking force, and the nu = 0 optimum meets them",
          "[four-bar][berkof-lowen]") {
    for (const Case& c : cases()) {
        INFO(c.name);
        const FourBar& f = c.linkage;
        const ref::Geometry g = geometry_of(f);
        const double M = f.crank_mass + f.coupler_mass + f.rocker_mass, L = std::max({f.crank_length, f.coupler_length,
                                                                                      f.rocker_length});
        const double omega = c.rpm * std::numbers::pi / 30.0, force_scale = M * L * omega * omega;
        // A box that holds the balanced designs: each centre within three link lengths.
        Problem problem = problem_of(c, 0.0);
        for (int i = 0; i < 3; ++i) {
            const double l = i == 0 ? f.crank_length : i == 1 ? f.coupler_length : f.rocker_length;
            problem.design.lower.segment<2>(3 * i + 1).setConstant(-3 * l);
            problem.design.upper.segment<2>(3 * i + 1).setConstant(3 * l);
        }
        const equibal::PreparedProblem prepared = equibal::prepare(problem);

        // A design built from the conditions (any coupler centre, any radii): F_sh = 0 at every state.
        const std::array<ref::Link, 3> balanced = ref::berkof_lowen_design(
            g, {f.crank_mass, f.coupler_mass, f.rocker_mass}, Vector2d(0.37 * f.coupler_length, 0.11 * f.coupler_length),
            {0.3 * f.crank_length, 0.25 * f.coupler_length, 0.2 * f.rocker_length});
        DesignVector z(9);
        for (int i = 0; i < 3; ++i) z.segment<3>(3 * i) << balanced[i].r, balanced[i].xC, balanced[i].yC;
        const equibal::Curves curves = equibal::curves_at(prepared, z);
        double moment = 0.0;
        for (std::size_t k = 0; k < curves.force_x.size(); ++k) {
            CHECK(std::hypot(curves.force_x[k], curves.force_y[k]) <= 1e-9 * force_scale);
            moment = std::max(moment, std::abs(curves.torque[k]));
        }
        CHECK(moment > 1e-3 * force_scale * L);  // the moment is not balanced by it

        // The force-only optimum: F_sh = 0 to rounding, the conditions met, certified.
        const equibal::BalancingResult r = equibal::balance(prepared, 0.0);
        INFO(r.optimizer.global);
        CHECK(r.optimizer.global.rfind("certified", 0) == 0);
        for (std::size_t k = 0; k < r.balanced.force_x.size(); ++k)
            CHECK(std::hypot(r.balanced.force_x[k], r.balanced.force_y[k]) <= 1e-7 * force_scale);
        const std::vector<double> optimum(r.z_balanced.data(), r.z_balanced.data() + 9);
        const ref::BerkofLowenResiduals residuals = ref::berkof_lowen_residuals(g, links_of(f, optimum));
        CHECK(residuals.crank.norm() <= 1e-7 * M * L);
        CHECK(residuals.rocker.norm() <= 1e-7 * M * L);
    }
}

TEST_CASE("the convex-relaxation certificate holds for three designed links: no random design does better",
          "[four-bar][global]") {
    // pi_i = m_i (xC_i, yC_i, t_i), t_i = r_i^2 + xC_i^2 + yC_i^2: f is a convex quadratic in (xC, yC, t) of all
    // three links, and the box is a product of one convex set per link but for each r_i <= upper. So a KKT
    // point with no radius on its upper bound is the global optimum, for any number of links.
    for (const Case& c : cases()) {
        for (double nu : {0.5, 1.0}) {
            INFO(c.name << ", nu " << nu);
            const Problem problem = problem_of(c, nu);
            const equibal::PreparedProblem prepared = equibal::prepare(problem);
            const equibal::BalancingResult r = equibal::balance(prepared, nu);
            INFO(r.optimizer.global);
            REQUIRE(r.optimizer.global.rfind("certified", 0) == 0);
            const equibal::ObjectiveForm form =
                equibal::collapse_objective(prepared.regressor, nu, equibal::Scales::of(prepared.linkage));
            std::mt19937 rng(2026);
            DesignVector z(9);
            for (int sample = 0; sample < 3000; ++sample) {
                for (int i = 0; i < 9; ++i)
                    z(i) = std::uniform_real_distribution<double>(problem.design.lower(i), problem.design.upper(i))(rng);
                CHECK(equibal::objective(form, prepared.linkage, z) >= r.objective_balanced * (1.0 - 1e-12));
            }
        }
    }
}

TEST_CASE("the assembly is the one asked for at every state", "[four-bar][kinematics]") {
    for (const Case& c : cases()) {
        INFO(c.name);
        const equibal::LinkageModel model = equibal::linkage_model(problem_of(c).mechanism);
        const equibal::KinematicData data = equibal::kinematics(model, 361);
        const double sign = c.linkage.assembly == equibal::Assembly::Open ? 1.0 : -1.0;
        for (int k = 0; k < data.size(); ++k) {
            const Vector2d B = data.position_of(k, 1), C = data.position_of(k, 2), D = data.position_of(k, 3);
            CHECK(sign * equibal::cross(D - B, C - B) > 0.0);
            CHECK((C - B).norm() == Approx(c.linkage.coupler_length).epsilon(1e-12));
            CHECK((C - D).norm() == Approx(c.linkage.rocker_length).epsilon(1e-12));
        }
    }
}

namespace {

std::string four_bar_file(double l0, double l1, double l2, double l3) {
    return fmt::format("[mechanism]\nlinkage = \"four_bar\"\nrocker_pivot = [{}, 0.0]\ncrank_length = {}\n"
                       "coupler_length = {}\nrocker_length = {}\n", l0, l1, l2, l3) +
           "speed_rpm = 300.0\n[mass]\ncrank = 1.0\ncoupler = 1.0\nrocker = 1.0\n[design]\n"
           "initial = [0.01, 0.01, 0.0, 0.01, 0.01, 0.0, 0.01, 0.01, 0.0]\n"
           "lower = [0.0, -1.0, -1.0, 0.0, -1.0, -1.0, 0.0, -1.0, -1.0]\n"
           "upper = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n";
}

std::string refusal(const std::string& text) {
    try {
        (void)equibal::io::parse_problem(text, "four_bar.toml");
    } catch (const equibal::io::InputError& e) {
        return e.what();
    }
    return "accepted";
}

}  // namespace

TEST_CASE("a four-bar whose crank cannot turn, or that passes near its toggle, is refused with one line",
          "[four-bar][io]") {
    using Catch::Matchers::Contains;
    CHECK(refusal(four_bar_file(0.3, 0.08, 0.28, 0.2)) == "accepted");
    CHECK(refusal(four_bar_file(0.1, 0.3, 0.35, 0.32)) == "accepted");  // a drag link
    // s + l = 0.5 > p + q = 0.45
    CHECK_THAT(refusal(four_bar_file(0.3, 0.2, 0.25, 0.2)), Contains("mechanism.crank_length") && Contains("non-Grashof"));
    // a parallelogram: s + l = p + q
    CHECK_THAT(refusal(four_bar_file(0.3, 0.1, 0.3, 0.1)), Contains("change-point"));
    // Grashof, the coupler shortest: a double-rocker
    CHECK_THAT(refusal(four_bar_file(0.3, 0.25, 0.08, 0.28)), Contains("only rocks") && Contains("double-rocker"));
    // |D - B| reaches l2 + l3 - 1e-8: inside the turn by a hair, refused near the toggle
    const double l3 = 0.3 + 0.08 - 0.28 + 1e-8;  // l0 + l1 = l2 + l3 - 1e-8
    CHECK_THAT(refusal(four_bar_file(0.3, 0.08, 0.28, l3)), Contains("mechanism.rocker_length") && Contains("toggle"));
    // The other linkage's keys are named as such, and the design needs nine numbers.
    std::string slider_key = four_bar_file(0.3, 0.08, 0.28, 0.2);
    slider_key.insert(slider_key.find("speed_rpm"), "slider_line_point = [0.0, 0.0]\n");
    CHECK_THAT(refusal(slider_key), Contains("mechanism.slider_line_point") && Contains("slider_crank"));
    std::string six = four_bar_file(0.3, 0.08, 0.28, 0.2);
    six.replace(six.find("initial = ["), std::string("initial = [0.01, 0.01, 0.0, ").size(), "initial = [");
    CHECK_THAT(refusal(six), Contains("design.initial") && Contains("exactly 9 numbers"));
    CHECK_THAT(refusal("[mechanism]\nlinkage = \"six_bar\"\n"), Contains("mechanism.linkage") && Contains("four_bar"));
    for (const std::string& text : {four_bar_file(0.3, 0.2, 0.25, 0.2), four_bar_file(0.3, 0.1, 0.3, 0.1)})
        CHECK(refusal(text).find('\n') == std::string::npos);
}

TEST_CASE("a change point whose lengths are not exact in binary is called one, and a near toggle is not",
          "[four-bar][io]") {
    using Catch::Matchers::Contains;
    // Issue 21: l0 + l1 = 0.7999999999999999 and l2 + l3 = 0.8 as doubles: "within 1.4e-16 of its toggle".
    CHECK_THAT(refusal(four_bar_file(0.7, 0.1, 0.5, 0.3)), Contains("change-point"));
    // The same linkage with l3 a little longer turns, |D - B| up to l0 + l1 = 0.8 and l2 + l3 = 0.8 + d: a
    // margin of d / (0.8 + d), accepted from kToggleMargin = 1e-6 on and called near its toggle below it,
    // down to margins a hundred times the doubles' rounding (8 ulps of the lengths' sum, about 4e-15).
    CHECK(refusal(four_bar_file(0.7, 0.1, 0.5, 0.3 + 2e-6)) == "accepted");
    for (const double d : {5e-7, 1e-10, 1e-13}) {
        INFO("l3 = 0.3 + " << d);
        const std::string message = refusal(four_bar_file(0.7, 0.1, 0.5, 0.3 + d));
        CHECK_THAT(message, Contains("toggle") && Contains("mechanism.rocker_length"));
        CHECK(message.find("change-point") == std::string::npos);
    }
    // Within rounding of the change point from either side, and at its other end (|l0 - l1| = |l2 - l3|).
    CHECK_THAT(refusal(four_bar_file(0.7, 0.1, 0.5, 0.3 + 1e-16)), Contains("change-point"));
    CHECK_THAT(refusal(four_bar_file(0.7, 0.1, 0.5, 0.3 - 1e-16)), Contains("change-point"));
    CHECK_THAT(refusal(four_bar_file(0.3, 0.1, 0.7, 0.5)), Contains("change-point"));
    // A hair beyond rounding on the other side: no link turns.
    CHECK_THAT(refusal(four_bar_file(0.7, 0.1, 0.5, 0.3 - 1e-13)), Contains("non-Grashof"));
}

TEST_CASE("a four-bar's description names its own links and words: no slider, no slide", "[four-bar][solution]") {
    const Problem problem = problem_of(cases()[0]);
    const equibal::PreparedProblem prepared = equibal::prepare(problem);
    const equibal::Solution s = equibal::describe(prepared, equibal::balance(prepared, 0.5));
    CHECK(s.linkage == "four-bar");
    REQUIRE(s.links.size() == 3);
    CHECK(s.links[2].name == "rocker");
    CHECK(s.links[2].joints == std::vector<std::string>{"D", "C"});
    CHECK(s.guides.empty());
    CHECK(s.design.size() == 9);
    CHECK(s.design[8].name == "yC3");
    CHECK(s.point("D").fixed);
    CHECK(s.words.characteristic_points == std::vector<std::string>{"O", "D"});
    for (const double x : s.characteristic_length) CHECK(x == Approx(0.3).epsilon(1e-15));
    std::string words = s.words.description + s.words.constraints + s.words.characteristic_length;
    for (const auto& p : s.parameters) words += p.description;
    for (const auto& w : s.words.kinematic_groups) words += w;
    CHECK(words.find("slid") == std::string::npos);
}
