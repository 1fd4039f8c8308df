// Mechanism files in (every rejected input names its key), results out (keys, round-trip numbers, CSV
// layout) and the all-or-nothing writer.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/results.hpp"
#include "support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using equibal::DesignVector;
using equibal::Problem;
using equibal::io::InputError;
namespace fs = std::filesystem;

namespace {

// A complete, valid file: the paper's case written out, one key per line (line numbers matter below).
const std::string kValid = R"(name = "case"
[mechanism]
crank_length = 0.25
coupler_length = 0.4
crank_pivot = [0.0, 0.0]
slider_line_point = [0.0, 0.0]
slider_line_direction = [1.0, 0.0]
speed_rpm = 500.0
[mass]
crank = 1.64346901
coupler = 2.51946901
slider = 0.0
[design]
initial = [0.082151536086865, 0.125, 0.0, 0.125142514390283, 0.2, 0.0]
lower = [0.0, -0.25, -0.25, 0.0, -0.4, -0.4]
upper = [0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4]
[balancing]
nu = 0.5
states = 361
)";

// `text` with one piece replaced; the piece must occur exactly once.
std::string replaced_in(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    REQUIRE(text.find(from, at + 1) == std::string::npos);
    text.replace(at, from.size(), to);
    return text;
}
std::string replaced(const std::string& from, const std::string& to) { return replaced_in(kValid, from, to); }

// The message of the InputError that parsing `text` must raise.
std::string error_of(const std::string& text) {
    try {
        (void)equibal::io::parse_problem(text, "case.toml");
    } catch (const InputError& e) {
        const std::string message = e.what();
        CHECK(message.find('\n') == std::string::npos);  // always one line
        return message;
    }
    FAIL("no InputError for:\n" << text);
    return {};
}

void require_same(const Problem& a, const Problem& b) {
    const equibal::Mechanism &m = a.mechanism, &n = b.mechanism;
    CHECK(m.name == n.name);
    CHECK(m.slider_crank().crank_length == n.slider_crank().crank_length);
    CHECK(m.slider_crank().coupler_length == n.slider_crank().coupler_length);
    CHECK(m.slider_crank().crank_pivot == n.slider_crank().crank_pivot);
    CHECK(m.slider_crank().slider_line_point == n.slider_crank().slider_line_point);
    CHECK(m.slider_crank().slider_line_direction == n.slider_crank().slider_line_direction);
    CHECK(m.speed_rpm == n.speed_rpm);
    CHECK(m.slider_crank().crank_mass == n.slider_crank().crank_mass);
    CHECK(m.slider_crank().coupler_mass == n.slider_crank().coupler_mass);
    CHECK(m.slider_crank().slider_mass == n.slider_crank().slider_mass);
    CHECK(m.triangle_orientation == n.triangle_orientation);
    CHECK(a.design.initial == b.design.initial);
    CHECK(a.design.lower == b.design.lower);
    CHECK(a.design.upper == b.design.upper);
    CHECK(a.settings.nu == b.settings.nu);
    CHECK(a.settings.states == b.settings.states);
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<double> fields_of(const std::string& row) {
    std::vector<double> out;
    std::istringstream in(row);
    for (std::string field; std::getline(in, field, ',');) out.push_back(std::stod(field));
    return out;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device device;
        path = fs::temp_directory_path() / fmt::format("equibal-test-io-{:08x}{:08x}", device(), device());
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

// One run of the paper's case, shared by the results tests, and its description.
const equibal::PreparedProblem& paper_prepared() {
    static const equibal::PreparedProblem prepared = equibal::prepare(Problem{});
    return prepared;
}
const equibal::BalancingResult& paper_result() {
    static const equibal::BalancingResult result = equibal::balance(paper_prepared(), 0.5);
    return result;
}
const equibal::Solution& paper_solution() {
    static const equibal::Solution solution = equibal::describe(paper_prepared(), paper_result());
    return solution;
}
const std::vector<std::string> kDesignNames = {"r1", "xC1", "yC1", "r2", "xC2", "yC2"};

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Good input

TEST_CASE("the paper's file and the embedded case are exactly the default Problem", "[io]") {
    require_same(equibal::io::read_problem(fs::path(EQUIBAL_SOURCE_DIR) / "examples" / "paper.toml"), Problem{});
    require_same(equibal::io::paper_problem(), Problem{});
    Problem written_out = equibal::io::parse_problem(kValid, "case.toml");
    CHECK(written_out.mechanism.name == "case");
    written_out.mechanism.name = "paper";
    require_same(written_out, Problem{});
}

TEST_CASE("integers are accepted where numbers are expected", "[io]") {
    const std::string text = replaced_in(replaced("crank_length = 0.25", "crank_length = 1"), "coupler_length = 0.4",
                                         "coupler_length = 2");
    const Problem p = equibal::io::parse_problem(text, "case.toml");
    CHECK(p.mechanism.slider_crank().crank_length == 1.0);
    CHECK(p.mechanism.slider_crank().coupler_length == 2.0);

    const Problem q = equibal::io::parse_problem(replaced("speed_rpm = 500.0", "speed_rpm = 1500"), "case.toml");
    CHECK(q.mechanism.speed_rpm == 1500.0);
    const Problem r = equibal::io::parse_problem(
        replaced("lower = [0.0, -0.25, -0.25, 0.0, -0.4, -0.4]", "lower = [0, -0.25, -0.25, 0, -0.4, -0.4]"),
        "case.toml");
    CHECK(r.design.lower == Problem{}.design.lower);
}

TEST_CASE("optional keys take their defaults and the name defaults to the file's stem", "[io]") {
    const std::string minimal = R"([mechanism]
crank_length = 0.3
coupler_length = 1.1
speed_rpm = 60
[mass]
crank = 2
coupler = 3
[design]
initial = [0.1, 0.1, 0, 0.2, 0.5, 0]
lower = [0, -0.3, -0.3, 0, -1, -1]
upper = [1, 0.3, 0.3, 1, 1, 1]
)";
    const Problem p = equibal::io::parse_problem(minimal, "some/folder/my_linkage.toml");
    CHECK(p.mechanism.name == "my_linkage");
    CHECK(p.mechanism.slider_crank().crank_pivot == equibal::Vector2d(0.0, 0.0));
    CHECK(p.mechanism.slider_crank().slider_line_point == equibal::Vector2d(0.0, 0.0));
    CHECK(p.mechanism.slider_crank().slider_line_direction == equibal::Vector2d(1.0, 0.0));
    CHECK(p.mechanism.slider_crank().slider_mass == 0.0);
    CHECK(p.mechanism.triangle_orientation == 0.0);
    CHECK(p.settings.nu == 0.5);
    CHECK(p.settings.states == 361);
    CHECK(p.mechanism.omega() == Approx(2.0 * std::numbers::pi));
}

TEST_CASE("triangle_orientation_deg is converted to radians", "[io]") {
    const Problem p = equibal::io::parse_problem(
        replaced("speed_rpm = 500.0", "speed_rpm = 500.0\ntriangle_orientation_deg = 90"), "case.toml");
    CHECK(p.mechanism.triangle_orientation == Approx(std::numbers::pi / 2).epsilon(1e-15));
}

TEST_CASE("the shipped examples parse to their documented values", "[io]") {
    const fs::path examples = fs::path(EQUIBAL_SOURCE_DIR) / "examples";
    const Problem offset = equibal::io::read_problem(examples / "offset.toml");
    CHECK(offset.mechanism.name == "offset");
    CHECK(offset.mechanism.slider_crank().slider_line_point == equibal::Vector2d(0.0, 0.05));
    CHECK(offset.mechanism.slider_crank().slider_mass == 0.5);
    const Problem heavy = equibal::io::read_problem(examples / "heavy_slider.toml");
    CHECK(heavy.mechanism.name == "heavy_slider");
    CHECK(heavy.mechanism.slider_crank().slider_mass > heavy.mechanism.slider_crank().crank_mass + heavy.mechanism.slider_crank().coupler_mass);
}

// ---------------------------------------------------------------------------------------------------------
// Bad input: each names the key (and the line where the file has one)

TEST_CASE("a misspelt key is rejected with its line and the closest known key", "[io][validation]") {
    const std::string msg = error_of(replaced("crank_length = 0.25", "crank_lenght = 0.25"));
    CHECK(msg == "case.toml:3: mechanism.crank_lenght: unknown key (did you mean mechanism.crank_length?)");
}

TEST_CASE("a key in the wrong table suggests the table it belongs to", "[io][validation]") {
    const std::string msg = error_of(replaced("speed_rpm = 500.0", "speed_rpm = 500.0\ncrank = 1"));
    CHECK_THAT(msg, StartsWith("case.toml:9: mechanism.crank: unknown key"));
    CHECK_THAT(msg, Contains("did you mean mass.crank?"));
}

TEST_CASE("an unknown table is rejected", "[io][validation]") {
    CHECK_THAT(error_of(replaced("[balancing]", "[balancin]")), Contains("balancin: unknown key (did you mean balancing?)"));
    const std::string far = error_of(kValid + "[render]\nwidth = 3\n");
    CHECK_THAT(far, StartsWith("case.toml:20: render: unknown key"));
    CHECK_THAT(error_of(replaced("[mass]", "[mass.extra]\nvalue = 1\n[mass]")), Contains("mass.extra: unknown key"));
}

TEST_CASE("of several unknown keys the first in the file is reported", "[io][validation]") {
    std::string text = replaced("nu = 0.5", "nuu = 0.5");
    text.replace(text.find("crank = 1.6"), 5, "crnak");
    CHECK_THAT(error_of(text), StartsWith("case.toml:10: mass.crnak: unknown key (did you mean mass.crank?)"));
}

TEST_CASE("a missing required key is named", "[io][validation]") {
    CHECK_THAT(error_of(replaced("crank_length = 0.25\n", "")), Contains("mechanism.crank_length: missing required key"));
    CHECK_THAT(error_of(replaced("speed_rpm = 500.0\n", "")), Contains("mechanism.speed_rpm: missing required key"));
    CHECK_THAT(error_of(replaced("coupler = 2.51946901\n", "")), Contains("mass.coupler: missing required key"));
    CHECK_THAT(error_of(replaced("upper = [0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4]\n", "")),
               Contains("design.upper: missing required key"));
}

TEST_CASE("a missing required table is named", "[io][validation]") {
    const std::string text = kValid.substr(0, kValid.find("[design]")) + kValid.substr(kValid.find("[balancing]"));
    CHECK(error_of(text) == "case.toml: design: missing required table [design]");
    CHECK_THAT(error_of(""), Contains("mechanism: missing required table"));
}

TEST_CASE("a string where a number is expected is rejected", "[io][validation]") {
    CHECK(error_of(replaced("crank_length = 0.25", "crank_length = \"0.25\"")) ==
          "case.toml:3: mechanism.crank_length: must be a number, got a string \"0.25\"");
    CHECK_THAT(error_of(replaced("nu = 0.5", "nu = true")), Contains("balancing.nu: must be a number, got a boolean"));
}

TEST_CASE("a table where an array is expected is rejected", "[io][validation]") {
    const std::string msg = error_of(replaced("crank_pivot = [0.0, 0.0]", "crank_pivot = { x = 0.0, y = 0.0 }"));
    CHECK(msg == "case.toml:5: mechanism.crank_pivot: must be an array of exactly 2 numbers, got a table");
    CHECK(error_of("balancing = 0.5\n" + kValid.substr(0, kValid.find("[balancing]"))) ==
          "case.toml:1: balancing: must be a table, got 0.5");
}

TEST_CASE("a design vector must have exactly 6 numbers", "[io][validation]") {
    CHECK_THAT(error_of(replaced("lower = [0.0, -0.25, -0.25, 0.0, -0.4, -0.4]", "lower = [0.0, -0.25, -0.25, 0.0, -0.4]")),
               Contains("design.lower: must be an array of exactly 6 numbers, got an array of 5 elements"));
    CHECK_THAT(error_of(replaced("initial = [0.082151536086865,", "initial = [0.0, 0.082151536086865,")),
               Contains("design.initial: must be an array of exactly 6 numbers, got an array of 7 elements"));
    CHECK_THAT(error_of(replaced("0.125, 0.0, 0.125142514390283", "0.125, \"zero\", 0.125142514390283")),
               Contains("design.initial[2] (yC1): must be a number, got a string \"zero\""));
}

TEST_CASE("a point must have exactly 2 numbers", "[io][validation]") {
    CHECK_THAT(error_of(replaced("slider_line_point = [0.0, 0.0]", "slider_line_point = [0.0, 0.0, 0.0]")),
               Contains("mechanism.slider_line_point: must be an array of exactly 2 numbers, got an array of 3"));
    CHECK_THAT(error_of(replaced("crank_pivot = [0.0, 0.0]", "crank_pivot = 0.0")),
               Contains("mechanism.crank_pivot: must be an array of exactly 2 numbers, got 0"));
    CHECK_THAT(error_of(replaced("crank_pivot = [0.0, 0.0]", "crank_pivot = [0.0, [1]]")),
               Contains("mechanism.crank_pivot[1]: must be a number, got an array of 1 element"));
}

TEST_CASE("NaN and infinities are rejected", "[io][validation]") {
    CHECK(error_of(replaced("crank_length = 0.25", "crank_length = nan")) ==
          "case.toml:3: mechanism.crank_length: must be a finite number, got nan");
    CHECK_THAT(error_of(replaced("coupler = 2.51946901", "coupler = inf")),
               Contains("mass.coupler: must be a finite number, got inf"));
    CHECK_THAT(error_of(replaced("upper = [0.780044250948621,", "upper = [+inf,")),
               Contains("design.upper[0] (r1): must be a finite number"));
}

TEST_CASE("a negative or zero mass is rejected, but the slider's may be zero", "[io][validation]") {
    CHECK(error_of(replaced("crank = 1.64346901", "crank = -1")) ==
          "case.toml:10: mass.crank: must be a positive number, got -1");
    CHECK_THAT(error_of(replaced("coupler = 2.51946901", "coupler = 0")), Contains("mass.coupler: must be a positive number, got 0"));
    CHECK_THAT(error_of(replaced("slider = 0.0", "slider = -0.5")), Contains("mass.slider: must be a number >= 0, got -0.5"));
    CHECK(equibal::io::parse_problem(replaced("slider = 0.0", "slider = 0"), "case.toml").mechanism.slider_crank().slider_mass == 0.0);
}

TEST_CASE("a negative or zero length is rejected", "[io][validation]") {
    CHECK_THAT(error_of(replaced("crank_length = 0.25", "crank_length = 0")),
               Contains("mechanism.crank_length: must be a positive number, got 0"));
    CHECK_THAT(error_of(replaced("coupler_length = 0.4", "coupler_length = -0.4")),
               Contains("mechanism.coupler_length: must be a positive number, got -0.4"));
}

TEST_CASE("a coupler too short for the crank to turn fully is rejected", "[io][validation]") {
    const std::string in_line = error_of(replaced("coupler_length = 0.4", "coupler_length = 0.25"));
    CHECK_THAT(in_line, StartsWith("case.toml:4: mechanism.coupler_length: must be longer than crank_length"));
    CHECK_THAT(in_line, Contains("full revolution"));
    // An offset slide line needs a longer coupler: l2 > l1 + e = 0.25 + 0.05.
    const std::string offset = replaced("slider_line_point = [0.0, 0.0]", "slider_line_point = [3.0, 0.05]");
    const std::string too_short = replaced_in(offset, "coupler_length = 0.4", "coupler_length = 0.29");
    CHECK_THAT(error_of(too_short), Contains("(0.25 + 0.05 = 0.3)"));
    const std::string long_enough = replaced_in(offset, "coupler_length = 0.4", "coupler_length = 0.31");
    CHECK(equibal::io::parse_problem(long_enough, "case.toml").mechanism.slider_crank().coupler_length == 0.31);
}

TEST_CASE("a lower bound above its upper bound names the component", "[io][validation]") {
    const std::string msg = error_of(replaced("lower = [0.0, -0.25, -0.25, 0.0,", "lower = [0.0, -0.25, -0.25, 0.7,"));
    CHECK(msg == "case.toml:15: design.lower[3] (r2): must not exceed design.upper[3] (r2) = 0.630007166350541, got 0.7");
}

TEST_CASE("an initial guess outside its bounds names the component", "[io][validation]") {
    const std::string msg = error_of(replaced("initial = [0.082151536086865, 0.125,", "initial = [0.082151536086865, 0.3,"));
    CHECK_THAT(msg, StartsWith("case.toml:14: design.initial[1] (xC1): must lie within [lower, upper] = [-0.25, 0.25]"));
    CHECK_THAT(msg, Contains("got 0.3"));
}

TEST_CASE("a negative bound on a radius is rejected", "[io][validation]") {
    CHECK_THAT(error_of(replaced("lower = [0.0,", "lower = [-0.1,")), Contains("design.lower[0] (r1): a radius"));
    CHECK_THAT(error_of(replaced("lower = [0.0, -0.25, -0.25, 0.0,", "lower = [0.0, -0.25, -0.25, -1e-9,")),
               Contains("design.lower[3] (r2): a radius"));
}

TEST_CASE("nu outside [0, 1] is rejected", "[io][validation]") {
    CHECK_THAT(error_of(replaced("nu = 0.5", "nu = 1.5")), Contains("balancing.nu: must be a number in [0, 1]"));
    CHECK_THAT(error_of(replaced("nu = 0.5", "nu = -0.1")), Contains("got -0.1"));
    CHECK(equibal::io::parse_problem(replaced("nu = 0.5", "nu = 1"), "case.toml").settings.nu == 1.0);
}

TEST_CASE("states below 3 or not an integer are rejected", "[io][validation]") {
    CHECK_THAT(error_of(replaced("states = 361", "states = 2")), Contains("balancing.states: must be an integer in [3,"));
    CHECK_THAT(error_of(replaced("states = 361", "states = 361.5")),
               Contains("balancing.states: must be an integer, got 361.5"));
    CHECK_THAT(error_of(replaced("states = 361", "states = 361.0")), Contains("write 361 without the decimal point"));
    CHECK_THAT(error_of(replaced("states = 361", "states = 10000000000")), Contains("balancing.states"));
    CHECK(equibal::io::parse_problem(replaced("states = 361", "states = 3"), "case.toml").settings.states == 3);
}

TEST_CASE("a zero slide direction is rejected", "[io][validation]") {
    CHECK(error_of(replaced("slider_line_direction = [1.0, 0.0]", "slider_line_direction = [0, 0.0]")) ==
          "case.toml:7: mechanism.slider_line_direction: must be a non-zero vector, got [0, 0]");
}

TEST_CASE("a zero or negative speed is rejected", "[io][validation]") {
    CHECK_THAT(error_of(replaced("speed_rpm = 500.0", "speed_rpm = 0")), Contains("mechanism.speed_rpm: must be a positive number, got 0"));
    CHECK_THAT(error_of(replaced("speed_rpm = 500.0", "speed_rpm = -500")), Contains("mechanism.speed_rpm: must be a positive number, got -500"));
}

TEST_CASE("a name that is not a plain file name is rejected", "[io][validation]") {
    const std::string bad = GENERATE(as<std::string>{}, "../x", "/tmp/x", "a/b", "", ".", "..", "a\\\\b", "two\\nlines");
    const std::string msg = error_of(replaced("name = \"case\"", "name = \"" + bad + "\""));
    CHECK_THAT(msg, StartsWith("case.toml:1: name: must be a plain file name"));
    CHECK(equibal::io::parse_problem(replaced("name = \"case\"", "name = \"my case-2.v1\""), "case.toml").mechanism.name ==
          "my case-2.v1");
    CHECK_THAT(error_of(replaced("name = \"case\"", "name = 3")), Contains("name: must be a string, got 3"));
}

TEST_CASE("a TOML syntax error gives file, line and column", "[io][validation]") {
    const std::string msg = error_of(replaced("nu = 0.5", "nu = = 0.5"));
    CHECK_THAT(msg, StartsWith("case.toml:18:6: "));
    CHECK(msg.size() > std::string("case.toml:18:6: ").size());
    CHECK_THAT(error_of(kValid + "[mass]\n"), StartsWith("case.toml:20:"));  // a table defined twice
}

TEST_CASE("user text in messages is escaped to keep them on one line", "[io][validation]") {
    const std::string msg = error_of(replaced("[balancing]", "[balancing]\n\"odd\\nkey\" = 1"));
    CHECK_THAT(msg, Contains("balancing.odd\\nkey: unknown key"));
}

TEST_CASE("a missing or unreadable file is an InputError naming it", "[io][validation]") {
    const TempDir dir;
    const fs::path missing = dir.path / "absent.toml";
    try {
        (void)equibal::io::read_problem(missing);
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) == missing.string() + ": no such file");
    }
    try {
        (void)equibal::io::read_problem(dir.path);
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK_THAT(std::string(e.what()), Contains("is a folder"));
    }
    std::ofstream(dir.path / "bad.toml") << replaced("crank = 1.64346901", "crank = -1");
    try {
        (void)equibal::io::read_problem(dir.path / "bad.toml");
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) == (dir.path / "bad.toml").string() + ":10: mass.crank: must be a positive number, got -1");
    }
}

TEST_CASE("command-line overrides are checked like the file and name the option", "[io][validation]") {
    Problem p;
    equibal::io::apply_overrides(p, 0.25, 721);
    CHECK(p.settings.nu == 0.25);
    CHECK(p.settings.states == 721);
    equibal::io::apply_overrides(p, std::nullopt, std::nullopt);
    CHECK(p.settings.nu == 0.25);

    CHECK_THROWS_WITH(equibal::io::apply_overrides(p, 1.5, std::nullopt), StartsWith("--nu: must be a number in [0, 1]"));
    CHECK_THROWS_WITH(equibal::io::apply_overrides(p, std::nan(""), std::nullopt), StartsWith("--nu:"));
    CHECK_THROWS_WITH(equibal::io::apply_overrides(p, std::nullopt, 2), StartsWith("--states: must be an integer in [3,"));
    CHECK_THROWS_AS(equibal::io::apply_overrides(p, std::nullopt, 2), InputError);
    CHECK(p.settings.nu == 0.25);  // a rejected override changes nothing
    CHECK(p.settings.states == 721);

    CHECK_NOTHROW(equibal::io::check_nu_steps(2));
    CHECK_THROWS_WITH(equibal::io::check_nu_steps(1), StartsWith("--nu-steps: must be an integer in [2,"));
}

// ---------------------------------------------------------------------------------------------------------
// Results out

TEST_CASE("results_json holds the required keys and round-trips every number", "[io][results]") {
    const Problem problem;
    const equibal::BalancingResult& r = paper_result();
    const nlohmann::json j = nlohmann::json::parse(equibal::io::results_json(paper_solution()));

    for (const char* key : {"name", "design_variables", "nu", "states", "initial", "balanced", "bounds",
                            "reduction_percent", "no_effect", "optimizer", "mechanism", "equibal_version", "curves"})
        CHECK(j.contains(key));
    CHECK(j["name"] == "paper");
    CHECK(j["equibal_version"] == EQUIBAL_VERSION);
    CHECK(j["design_variables"] == nlohmann::json({"r1", "xC1", "yC1", "r2", "xC2", "yC2"}));
    CHECK(j["no_effect"] == nlohmann::json({"r1"}));
    CHECK(j["states"] == 361);
    CHECK(j["nu"].get<double>() == 0.5);
    for (const char* key : {"algorithm", "status", "evaluations", "starts", "seconds", "objective", "projected_gradient_norm"})
        CHECK(j["optimizer"].contains(key));
    for (const char* key : {"torque", "force_x", "force_y"}) {
        CHECK(j["initial"]["peak"].contains(key));
        CHECK(j["reduction_percent"].contains(key));
    }

    // Exact round trips, not approximations.
    for (std::size_t i = 0; i < 6; ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        CHECK(j["balanced"]["z"][i].get<double>() == r.z_balanced(k));
        CHECK(j["initial"]["z"][i].get<double>() == r.z_initial(k));
        CHECK(j["bounds"]["upper"][i].get<double>() == problem.design.upper(k));
    }
    CHECK(j["balanced"]["objective"].get<double>() == r.objective_balanced);
    CHECK(j["initial"]["rms_torque_coefficient"].get<double>() == r.initial.rms_torque_coefficient);
    CHECK(j["reduction_percent"]["force_x"].get<double>() == r.reduction_percent.force_x);
    CHECK(j["curves"]["balanced"]["force_y"].get<std::vector<double>>() == r.balanced.force_y);
    CHECK(j["curves"]["crank_angle_deg"].get<std::vector<double>>() == r.crank_angle_deg);
    CHECK(j["mechanism"]["crank_mass_kg"].get<double>() == 1.64346901);
    CHECK(j["mechanism"]["crank_length_m"].get<double>() == 0.25);
    CHECK(j["mechanism"]["speed_rpm"].get<double>() == 500.0);
}

TEST_CASE("results_json curves: one value per state, joints in their places", "[io][results]") {
    const equibal::BalancingResult& r = paper_result();
    const nlohmann::json c = nlohmann::json::parse(equibal::io::results_json(paper_solution()))["curves"];
    for (const char* set : {"initial", "balanced"}) {
        for (const char* key : {"torque", "force_x", "force_y", "motor_torque", "force_coefficient", "torque_coefficient"})
            CHECK(c[set][key].size() == 361);
        const nlohmann::json& joints = c[set]["joints"];
        for (const char* joint : {"O", "B", "C"}) {
            CHECK(joints[joint]["fx"].size() == 361);
            CHECK(joints[joint]["fy"].size() == 361);
        }
        CHECK(joints["P"]["normal_force"].size() == 361);
        CHECK(joints["P"]["couple"].size() == 361);
    }
    for (const char* key : {"Pi1", "Pi2", "Pi3"}) CHECK(c["dimensionless"][key].size() == 361);

    // With the slide line along x the guide pushes along y only, so the base feels minus O's force in x.
    const auto fx = c["initial"]["force_x"].get<std::vector<double>>();
    const auto O_fx = c["initial"]["joints"]["O"]["fx"].get<std::vector<double>>();
    const auto O_fy = c["initial"]["joints"]["O"]["fy"].get<std::vector<double>>();
    const auto P_n = c["initial"]["joints"]["P"]["normal_force"].get<std::vector<double>>();
    const auto fy = c["initial"]["force_y"].get<std::vector<double>>();
    for (std::size_t k = 0; k < fx.size(); ++k) {
        CHECK(fx[k] == Approx(-O_fx[k]).margin(1e-9));
        CHECK(fy[k] == Approx(-(O_fy[k] + P_n[k])).margin(1e-9));
    }
    CHECK(c["balanced"]["torque_coefficient"][90].get<double>() == r.balanced.coefficients[90].Pi5);
    CHECK(c["dimensionless"]["Pi1"][90].get<double>() == r.initial.coefficients[90].Pi1);
}

TEST_CASE("curves_csv: the pgfplots header and one round-tripping row per state", "[io][results]") {
    const equibal::BalancingResult& r = paper_result();
    const std::vector<std::string> lines = lines_of(equibal::io::curves_csv(paper_solution()));
    REQUIRE(lines.size() == 362);
    CHECK(lines[0] ==
          "crank_angle_deg,torque_initial,torque_balanced,force_x_initial,force_x_balanced,force_y_initial,"
          "force_y_balanced,motor_torque_initial,motor_torque_balanced");
    const std::vector<double> row = fields_of(lines[91]);  // state 90: 90 degrees
    REQUIRE(row.size() == 9);
    CHECK(row[0] == r.crank_angle_deg[90]);
    CHECK(row[0] == Approx(90.0));
    CHECK(row[1] == r.initial.torque[90]);
    CHECK(row[4] == r.balanced.force_x[90]);
    CHECK(row[8] == r.balanced.motor_torque[90]);
}

TEST_CASE("pareto_csv: its header and one row per point", "[io][results]") {
    equibal::ParetoPoint a{0.0, 1.5, 0.1, 0.2, {}, {}, {}, {10.0, 20.0, 30.0}, std::vector<double>(6, 0.125)};
    equibal::ParetoPoint b{1.0, 1.0 / 3.0, 0.3, 0.4, {}, {}, {}, {40.0, 50.0, 60.0}, {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}};
    const std::vector<std::string> lines = lines_of(equibal::io::pareto_csv({a, b}, kDesignNames));
    REQUIRE(lines.size() == 3);
    CHECK(lines[0] ==
          "nu,objective,rms_force_coefficient,rms_torque_coefficient,reduction_torque_percent,"
          "reduction_force_x_percent,reduction_force_y_percent,r1,xC1,yC1,r2,xC2,yC2");
    CHECK(lines[1] == "0,1.5,0.1,0.2,10,20,30,0.125,0.125,0.125,0.125,0.125,0.125");
    const std::vector<double> row = fields_of(lines[2]);
    REQUIRE(row.size() == 13);
    CHECK(row[1] == 1.0 / 3.0);
    CHECK(row[12] == 0.5);
    CHECK(lines_of(equibal::io::pareto_csv({}, kDesignNames)).size() == 1);
}

// ---------------------------------------------------------------------------------------------------------
// The writer

TEST_CASE("write_files creates the folder and leaves no temporaries", "[io][write]") {
    const TempDir dir;
    const fs::path folder = dir.path / "output" / "case";
    equibal::io::write_files(folder, {{"a.txt", "first\n"}, {"b.csv", "x,y\n1,2\n"}});
    CHECK(read_text(folder / "a.txt") == "first\n");
    CHECK(read_text(folder / "b.csv") == "x,y\n1,2\n");
    equibal::io::write_files(folder, {{"a.txt", "second\n"}});
    CHECK(read_text(folder / "a.txt") == "second\n");
    int entries = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++entries;
    CHECK(entries == 2);
}

TEST_CASE("a failed write leaves earlier results untouched", "[io][write]") {
    const TempDir dir;
    const fs::path folder = dir.path / "case";
    equibal::io::write_files(folder, {{"results.json", "old\n"}, {"curves.csv", "old csv\n"}});

    // The second file cannot be created (its name is too long): the first must not replace the old one.
    const std::string too_long(300, 'x');
    CHECK_THROWS_AS(equibal::io::write_files(folder, {{"results.json", "new\n"}, {too_long, "?"}}),
                    equibal::io::OutputError);
    CHECK(read_text(folder / "results.json") == "old\n");

    // A folder in the way of the second file is found before anything is renamed.
    fs::create_directory(folder / "blocked");
    CHECK_THROWS_WITH(equibal::io::write_files(folder, {{"results.json", "new\n"}, {"blocked", "?"}}),
                      Contains("blocked"));
    CHECK(read_text(folder / "results.json") == "old\n");
    CHECK(read_text(folder / "curves.csv") == "old csv\n");

    int entries = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++entries;
    CHECK(entries == 3);  // results.json, curves.csv, blocked/: no temporaries left behind
}

TEST_CASE("write_files refuses a target that is a regular file and creates nothing on failure", "[io][write]") {
    const TempDir dir;
    const fs::path file = dir.path / "taken";
    std::ofstream(file) << "keep me";
    CHECK_THROWS_WITH(equibal::io::write_files(file, {{"results.json", "{}"}}),
                      Contains(file.string()) && Contains("not a folder"));
    CHECK_THROWS_AS(equibal::io::check_output_folder(file, {}), equibal::io::OutputError);
    CHECK(read_text(file) == "keep me");

    const fs::path fresh = dir.path / "fresh";
    CHECK_THROWS_AS(equibal::io::write_files(fresh, {{std::string(300, 'y'), "?"}}), equibal::io::OutputError);
    CHECK_FALSE(fs::exists(fresh));  // the folder made for the failed write is gone again
    CHECK(equibal::io::default_output_folder(Problem{}) == fs::path("output") / "paper");
}
