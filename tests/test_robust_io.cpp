// Issue 7, the inputs: every accepted mechanism file is computed exactly or refused with one line naming the
// file, the key and the cause; bounded reading; escaped names; a finite check of every written number.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"
#include "io/results.hpp"

using Catch::Matchers::Contains;
using equibal::Problem;
using equibal::io::InputError;
namespace fs = std::filesystem;

namespace {

// The paper's case in the file format, every key that the cases below change on a line of its own.
std::string paper_file(const std::string& mechanism_extra = "", const std::string& name = "name = \"case\"\n") {
    return name + R"([mechanism]
crank_length = 0.25
coupler_length = 0.4
speed_rpm = 500.0
)" + mechanism_extra +
           R"([mass]
crank = 1.64346901
coupler = 2.51946901
[design]
initial = [0.082151536086865, 0.125, 0.0, 0.125142514390283, 0.2, 0.0]
lower = [0.0, -0.25, -0.25, 0.0, -0.4, -0.4]
upper = [0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4]
)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return text;
}

// The InputError's message for `text`, or "" if it was accepted.
std::string refusal(const std::string& text, const std::string& source = "case.toml") {
    try {
        equibal::io::parse_problem(text, source);
    } catch (const InputError& e) {
        const std::string message = e.what();
        CHECK(message.find('\n') == std::string::npos);
        return message;
    }
    return "";
}

struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device device;
        path = fs::temp_directory_path() / fmt::format("equibal-test-robust-io-{:08x}{:08x}", device(), device());
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

// The x-force on the base of the in-line or offset slider-crank, in closed form: the slider C at
// x = l1 cos(phi) + s, s = sqrt(l2^2 - h^2), h = l1 sin(phi) - e (B's height over the slide line y = e), the
// crank's centre of mass at xC1 along OB turning at constant speed, the coupler's at xC2 along BC (yC = 0),
// no slider mass. F = -(m1 a1 + m2 a2), its peak over the states as the solver samples them.
double closed_form_peak_force_x(const Problem& p, double e) {
    const auto& m = p.mechanism;
    const double l1 = m.slider_crank().crank_length, l2 = m.slider_crank().coupler_length, w = m.omega();
    const double xC1 = p.design.initial(1), xC2 = p.design.initial(4);
    double peak = 0.0;
    for (int j = 0; j < p.settings.states; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / (p.settings.states - 1);
        const double c = std::cos(phi), s_phi = std::sin(phi);
        const double h = l1 * s_phi - e, dh = l1 * w * c, ddh = -l1 * w * w * s_phi;
        const double s = std::sqrt((l2 - h) * (l2 + h));  // factored: exact where h nears -l2
        const double aC = -l1 * w * w * c - (dh * dh + h * ddh) / s - (h * dh) * (h * dh) / (s * s * s);
        const double aB = -l1 * w * w * c;
        const double a1 = -xC1 * w * w * c, a2 = aB + (xC2 / l2) * (aC - aB);
        peak = std::max(peak, std::abs(m.slider_crank().crank_mass * a1 + m.slider_crank().coupler_mass * a2));
    }
    return peak;
}

}  // namespace

TEST_CASE("magnitudes where doubles stop being exact are refused, naming the key", "[robust][io]") {
    const std::string valid = paper_file();
    REQUIRE(refusal(valid).empty());
    struct Case {
        std::string from, to, key;
    };
    const std::vector<Case> cases = {
        {"crank = 1.64346901", "crank = 1e200", "mass.crank"},
        {"coupler = 2.51946901", "coupler = 1e-200", "mass.coupler"},
        {"speed_rpm = 500.0", "speed_rpm = 1e200", "mechanism.speed_rpm"},
        {"speed_rpm = 500.0", "speed_rpm = 1e-200", "mechanism.speed_rpm"},
        {"crank_length = 0.25", "crank_length = 1e-160", "mechanism.crank_length"},
        {"crank_length = 0.25", "crank_length = 5e-324", "mechanism.crank_length"},
        {"coupler_length = 0.4", "coupler_length = 1e307", "mechanism.coupler_length"},
        {"crank_length = 0.25", "crank_length = 1e-7", "mechanism.crank_length"},  // below 1e-6 of l2
    };
    for (const Case& c : cases) {
        INFO(c.to);
        const std::string message = refusal(replaced(valid, c.from, c.to));
        CHECK_THAT(message, Contains("case.toml:") && Contains(c.key));
    }
    // A slider mass too is either 0 or a normal magnitude.
    CHECK_THAT(refusal(replaced(valid, "[design]", "slider = 1e-300\n[design]")), Contains("mass.slider"));
    CHECK(refusal(replaced(valid, "[design]", "slider = 0\n[design]")).empty());
}

TEST_CASE("a pivot far away is refused naming it, and any length of slide direction is the same direction",
          "[robust][io]") {
    CHECK_THAT(refusal(paper_file("crank_pivot = [1e9, 0.0]\nslider_line_point = [1e9, 0.0]\n")),
               Contains("mechanism.crank_pivot[0]") && Contains("coupler lengths"));
    CHECK_THAT(refusal(paper_file("slider_line_point = [0.0, -1e9]\n")), Contains("mechanism.slider_line_point[1]"));

    // Issue 7: [1e200, 0] ended in "the position analysis did not converge" (its norm overflowed).
    const equibal::BalancingResult reference = equibal::balance(equibal::io::parse_problem(paper_file(), "case.toml"));
    for (const char* direction : {"[1e200, 0.0]", "[1e-300, 0.0]", "[4.0, 0]"}) {
        INFO(direction);
        const Problem p =
            equibal::io::parse_problem(paper_file(fmt::format("slider_line_direction = {}\n", direction)), "case.toml");
        CHECK(p.mechanism.slider_crank().slide_unit().isApprox(equibal::Vector2d(1.0, 0.0), 0.0));
        const equibal::BalancingResult r = equibal::balance(p);
        CHECK(r.objective_balanced == Approx(reference.objective_balanced).epsilon(1e-12));
    }
}

TEST_CASE("design bounds are checked in coupler lengths", "[robust][io]") {
    const std::string valid = paper_file();
    CHECK(refusal(replaced(valid, "upper = [0.780044250948621", "upper = [1e8")).empty());  // 2.5e8 coupler lengths
    CHECK_THAT(refusal(replaced(valid, "upper = [0.780044250948621", "upper = [1e12")),
               Contains("design.upper[0] (r1)") && Contains("coupler lengths"));
    CHECK_THAT(refusal(replaced(valid, "lower = [0.0, -0.25", "lower = [0.0, -1e300")),
               Contains("design.lower[1] (xC1)"));
}

TEST_CASE("near the dead point: refused within the margin, exact beyond it", "[robust][io]") {
    // The slide line 0.15 above O: the dead point is at l2 = l1 + e = 0.4.
    const std::string offset = "slider_line_point = [0.0, 0.15]\n";
    const double l1 = 0.25, e = 0.15;
    for (const double l2 : {std::nextafter(0.4, 1.0), 0.4 + 1e-15, 0.4 + 1e-12, 0.4 * (1 + 0.9e-8)}) {
        INFO(fmt::format("l2 = {}", l2));
        const std::string text =
            replaced(paper_file(offset), "coupler_length = 0.4", fmt::format("coupler_length = {}", l2));
        CHECK_THAT(refusal(text), Contains("mechanism.coupler_length") && Contains("dead point"));
    }
    // At l2 < l1 + e in decimal that rounding lets through (0.1 + 0.2 > 0.3 in doubles is the other way).
    const std::string locked =
        replaced(replaced(paper_file("slider_line_point = [0.0, 0.2]\n"), "crank_length = 0.25", "crank_length = 0.1"),
                 "coupler_length = 0.4", "coupler_length = 0.30000000000000004");
    CHECK_THAT(refusal(locked), Contains("mechanism.coupler_length"));

    // Past the margin the peak force agrees with the closed form; the margin was chosen so that it does.
    for (const double margin : {2e-8, 1e-6, 1e-3}) {
        const double l2 = (l1 + e) * (1.0 + margin);
        INFO(fmt::format("margin {} of l2", margin));
        std::string text = replaced(paper_file(offset), "coupler_length = 0.4", fmt::format("coupler_length = {}", l2));
        text = replaced(text, "lower = [0.0, -0.25, -0.25, 0.0, -0.4, -0.4]",
                        "lower = [0.0, -0.25, -0.25, 0.0, -0.5, -0.5]");
        text = replaced(text, "upper = [0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4]",
                        "upper = [0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.5, 0.5]");
        const Problem p = equibal::io::parse_problem(text, "case.toml");
        const equibal::BalancingResult r = equibal::balance(p);
        CHECK(r.initial.peak.force_x == Approx(closed_form_peak_force_x(p, e)).epsilon(1e-6));
    }
}

TEST_CASE("a mechanism file is read to at most 1 MiB, from a path or from standard input", "[robust][io]") {
    const TempDir dir;
    const fs::path big = dir.path / "big.toml";
    {
        std::ofstream out(big, std::ios::binary);
        out << paper_file() << std::string(equibal::io::kMaxFileBytes, '#') << "\n";
    }
    CHECK_THROWS_WITH(equibal::io::read_problem(big), Contains("big.toml") && Contains("1 MiB"));
    // A device that never ends is refused at the limit, not read until memory runs out.
    CHECK_THROWS_WITH(equibal::io::read_problem("/dev/zero"), Contains("/dev/zero") && Contains("1 MiB"));
    CHECK_THROWS_WITH(equibal::io::parse_problem(std::string(equibal::io::kMaxFileBytes + 1, ' '), "text"),
                      Contains("1 MiB"));
    // An empty name is not the paper's case.
    CHECK_THROWS_WITH(equibal::io::read_problem(""), Contains("empty"));
    // The system's reason, not "no such file", when a parent is a file.
    std::ofstream(dir.path / "plain") << "x";
    CHECK_THROWS_WITH(equibal::io::read_problem(dir.path / "plain" / "case.toml"), Contains("Not a directory"));
    CHECK_THROWS_WITH(equibal::io::read_problem(dir.path / "missing.toml"), Contains("no such file"));
    CHECK_THROWS_WITH(equibal::io::read_problem(dir.path), Contains("is a folder"));
}

TEST_CASE("file names and names are escaped in messages and checked before any computation", "[robust][io]") {
    // A file name with an escape sequence, a newline and a byte that is not UTF-8: each escaped.
    const std::string source = "evil\x1b[31m\nname\xff.toml";
    const std::string message = refusal(replaced(paper_file(), "crank = 1.64346901", "crank = -1"), source);
    CHECK(message.find('\x1b') == std::string::npos);
    CHECK(message.find('\xff') == std::string::npos);
    CHECK_THAT(message, Contains("evil\\x1b[31m\\nname\\xff.toml"));
    // toml++'s own message, which may hold newlines, is one line too.
    CHECK(refusal("[mechanism\ncrank_length = 1\n").find('\n') == std::string::npos);

    // No `name` key and a file name that is not UTF-8: the problem is named "mechanism", and results.json can
    // be written (issue 7: json's type_error.316 after the computation).
    Problem p = equibal::io::parse_problem(paper_file("", ""), "mech\xff.toml");
    CHECK(p.mechanism.name == "mechanism");
    p.settings.states = 9;
    const equibal::PreparedProblem prepared = equibal::prepare(p);
    CHECK_NOTHROW(equibal::io::results_json(equibal::describe(prepared, equibal::balance(prepared, 0.5))));
    // A valid UTF-8 name is kept.
    CHECK(equibal::io::parse_problem(paper_file("", ""), "Kurbeltrieb_\xc3\xa4.toml").mechanism.name ==
          "Kurbeltrieb_\xc3\xa4");
    // Names over 255 bytes cannot name a folder: refused on input, not after the computation.
    CHECK_THAT(refusal(paper_file("", fmt::format("name = \"{}\"\n", std::string(256, 'n')))), Contains("name"));
    CHECK(refusal(paper_file("", fmt::format("name = \"{}\"\n", std::string(255, 'n')))).empty());
    CHECK_FALSE(equibal::io::is_plain_file_name("a\xc3"));
    CHECK(equibal::io::escaped("tab\there\xc3\xa4\xe2\x82") == "tab\\there\xc3\xa4\\xe2\\x82");
}

TEST_CASE("every number written is finite, or nothing is written", "[robust][io]") {
    Problem p;
    p.settings.states = 9;
    const equibal::PreparedProblem prepared = equibal::prepare(p);
    equibal::Solution solution = equibal::describe(prepared, equibal::balance(prepared, 0.5));
    REQUIRE_NOTHROW(equibal::io::results_json(solution));
    solution.balanced.motor_torque[3] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(equibal::io::results_json(solution), equibal::io::NumericError);
    CHECK_THROWS_WITH(equibal::io::results_json(solution), Contains("motor_torque[3]"));
    CHECK_THROWS_WITH(equibal::io::curves_csv(solution), Contains("motor_torque_balanced in row 4"));
    solution.balanced.motor_torque[3] = 0.0;
    solution.optimizer.objective = std::nan("");
    CHECK_THROWS_WITH(equibal::io::results_json(solution), Contains("optimizer.objective"));

    std::vector<equibal::ParetoPoint> front(1);
    front[0] = {0.5, std::numeric_limits<double>::infinity(), 0.1, 0.1, {}, {}, {}, {}, {0, 0, 0, 0, 0, 0}};
    CHECK_THROWS_WITH(equibal::io::pareto_csv(front, {"r1", "xC1", "yC1", "r2", "xC2", "yC2"}),
                      Contains("objective in row 1"));
    front[0].objective = 1.0;
    front[0].z[4] = std::nan("");
    CHECK_THROWS_WITH(equibal::io::pareto_csv(front, {"r1", "xC1", "yC1", "r2", "xC2", "yC2"}), Contains("xC2"));
}
