// End to end: the equibal binary run in a fresh folder, its exit codes, what it prints and what it writes.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    REQUIRE(in);
    return nlohmann::json::parse(in);
}

struct Run {
    int exit_code;
    std::string out, err;
};

// A fresh, empty working folder for each test; logs are kept beside it so they never show up inside.
class Sandbox {
public:
    Sandbox() {
        std::random_device device;
        root_ = fs::temp_directory_path() / fmt::format("equibal-test-cli-{:08x}{:08x}", device(), device());
        fs::create_directories(work());
    }
    ~Sandbox() {
        std::error_code ignored;
        fs::remove_all(root_, ignored);
    }
    Sandbox(const Sandbox&) = delete;
    Sandbox& operator=(const Sandbox&) = delete;

    fs::path work() const { return root_ / "work"; }
    fs::path path(const std::string& relative) const { return work() / relative; }

    void write(const std::string& relative, const std::string& text) const {
        std::ofstream(path(relative), std::ios::binary) << text;
    }

    // Runs `equibal <arguments>` in work(); arguments are passed through the shell as written.
    Run run(const std::string& arguments) const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const std::string command = fmt::format("cd '{}' && '{}' {} > '{}' 2> '{}'", work().string(), EQUIBAL_EXECUTABLE,
                                                arguments, out.string(), err.string());
        const int status = std::system(command.c_str());
        // A signal (abort, crash) is never a valid outcome: report it as an impossible exit code.
        const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status;
        return {code, read_text(out), read_text(err)};
    }

private:
    fs::path root_;
};

std::string example(const std::string& name) { return (fs::path(EQUIBAL_SOURCE_DIR) / "examples" / name).string(); }

// The paper's case with the crank's mass made negative: a file that must be rejected.
std::string bad_paper_file() {
    std::string text = read_text(example("paper.toml"));
    const std::size_t at = text.find("crank = 1.64346901");
    REQUIRE(at != std::string::npos);
    text.replace(at, 18, "crank = -1.64346901");
    return text;
}

// Exactly one line on stderr, the error prefix first.
void check_one_error_line(const Run& run) {
    CHECK_THAT(run.err, StartsWith("equibal: error: "));
    CHECK(lines_of(run.err).size() == 1);
    CHECK(run.err.back() == '\n');
}

}  // namespace

TEST_CASE("solve without a file balances the paper's case as in Table 2", "[cli]") {
    const Sandbox box;
    const Run run = box.run("solve");
    REQUIRE(run.exit_code == 0);
    CHECK(run.err.empty());
    const nlohmann::json r = read_json(box.path("output/paper/results.json"));

    const std::vector<double> z = r["balanced"]["z"].get<std::vector<double>>();
    REQUIRE(z.size() == 6);
    CHECK(z[0] == 0.082151536086865);  // r1 has no effect: kept at z0
    CHECK(z[1] == Approx(-0.25).margin(1e-6));
    CHECK(z[2] == Approx(0.0).margin(1e-6));
    CHECK(z[3] == Approx(0.189068).margin(2e-5));
    CHECK(z[4] == Approx(0.134781).margin(2e-5));
    CHECK(z[5] == Approx(0.0).margin(1e-6));

    CHECK(r["reduction_percent"]["torque"].get<double>() >= 99.99);
    CHECK(r["reduction_percent"]["torque"].get<double>() <= 100.0);
    CHECK(r["reduction_percent"]["force_x"].get<double>() == Approx(65.93).margin(0.02));
    CHECK(r["reduction_percent"]["force_y"].get<double>() == Approx(98.70).margin(0.02));
    CHECK(r["initial"]["objective"].get<double>() == Approx(78.031).margin(1e-3));
    CHECK(r["balanced"]["objective"].get<double>() == Approx(3.34996).margin(1e-5));
    CHECK(r["no_effect"] == nlohmann::json({"r1"}));
    CHECK(r["name"] == "paper");
    CHECK(r["states"] == 361);
    CHECK(r["initial"]["z"][3].get<double>() == 0.125142514390283);
}

TEST_CASE("solve writes curves.csv: the header and one row per state", "[cli]") {
    const Sandbox box;
    REQUIRE(box.run("solve").exit_code == 0);
    const std::vector<std::string> lines = lines_of(read_text(box.path("output/paper/curves.csv")));
    REQUIRE(lines.size() == 362);
    CHECK(lines[0] ==
          "crank_angle_deg,torque_initial,torque_balanced,force_x_initial,force_x_balanced,force_y_initial,"
          "force_y_balanced,motor_torque_initial,motor_torque_balanced");
    CHECK_THAT(lines[1], StartsWith("0,"));
    CHECK_THAT(lines[361], StartsWith("360,"));
    CHECK_THAT(lines[181], StartsWith("180,"));
}

TEST_CASE("solve prints Table 2, the objective, the peaks and the optimizer", "[cli]") {
    const Sandbox box;
    const Run run = box.run("solve");
    REQUIRE(run.exit_code == 0);
    const std::vector<std::string> lines = lines_of(run.out);
    auto line_starting = [&](const std::string& start) {
        for (const std::string& line : lines)
            if (line.rfind(start, 0) == 0) return line;
        FAIL("no line starting with '" << start << "' in:\n" << run.out);
        return std::string();
    };
    CHECK_THAT(line_starting("Variable"), Contains("lower") && Contains("upper") && Contains("z0") &&
                                              Contains("optimum") && Contains("units"));
    // Nine significant digits, as Table 2 of the report: never more than 12 digits (issue 21).
    CHECK_THAT(line_starting("r1 "), Contains(" 0.0821515361 ") && Contains("(no effect: kept at z0)"));
    CHECK_THAT(line_starting("xC1 "), Contains(" -0.25 ") && !Contains("no effect"));
    CHECK_THAT(line_starting("r2 "), Contains(" 0.630007166 ") && Contains(" 0.18906"));
    CHECK_THAT(line_starting("objective"), Contains("78.031 -> 3.34996"));
    CHECK_THAT(line_starting("  force x"), Contains("65.93 %"));
    CHECK_THAT(line_starting("  force y"), Contains("98.70 %"));
    const nlohmann::json optimizer = read_json(box.path("output/paper/results.json"))["optimizer"];
    CHECK_THAT(line_starting("optimizer:"),
               Contains(optimizer["algorithm"].get<std::string>()) && Contains(optimizer["status"].get<std::string>()) &&
                   Contains(fmt::format("{} starts", optimizer["starts"].get<int>())) &&
                   Contains(fmt::format("{} evaluations", optimizer["evaluations"].get<int>())));
    CHECK_THAT(line_starting("wrote"), Contains("results.json") && Contains("curves.csv") && Contains("output/paper"));
}

TEST_CASE("a bad file exits 2 with one error line and writes nothing", "[cli]") {
    const Sandbox box;
    box.write("bad.toml", bad_paper_file());
    const Run run = box.run("solve bad.toml");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK_THAT(run.err, Contains("bad.toml:") && Contains("mass.crank: must be a positive number"));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("a bad file run into a folder with results leaves them byte-identical", "[cli]") {
    const Sandbox box;
    REQUIRE(box.run("solve").exit_code == 0);
    REQUIRE(box.run("solve --out kept").exit_code == 0);
    const std::string before = read_text(box.path("output/paper/results.json"));
    const std::string before_kept = read_text(box.path("kept/results.json"));
    const std::string curves_before = read_text(box.path("output/paper/curves.csv"));
    REQUIRE(!before.empty());

    box.write("bad.toml", bad_paper_file());  // its name is "paper": it would write to output/paper/
    CHECK(box.run("solve bad.toml").exit_code == 2);
    CHECK(box.run("solve bad.toml --out kept").exit_code == 2);
    CHECK(read_text(box.path("output/paper/results.json")) == before);
    CHECK(read_text(box.path("output/paper/curves.csv")) == curves_before);
    CHECK(read_text(box.path("kept/results.json")) == before_kept);
}

TEST_CASE("solve --nu outside [0, 1] exits 2 naming --nu", "[cli]") {
    const Sandbox box;
    const Run run = box.run("solve --nu 1.5");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK_THAT(run.err, Contains("--nu"));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("solve --states below 3 exits 2 naming --states", "[cli]") {
    const Sandbox box;
    const Run run = box.run("solve --states 2");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK_THAT(run.err, Contains("--states"));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("solve --states and --nu override the file", "[cli]") {
    const Sandbox box;
    REQUIRE(box.run("solve --states 37 --nu 0.25").exit_code == 0);
    const nlohmann::json r = read_json(box.path("output/paper/results.json"));
    CHECK(r["states"] == 37);
    CHECK(r["nu"].get<double>() == 0.25);
    CHECK(r["curves"]["crank_angle_deg"].size() == 37);
    CHECK(r["curves"]["crank_angle_deg"][1].get<double>() == Approx(10.0));
    CHECK(lines_of(read_text(box.path("output/paper/curves.csv"))).size() == 38);
}

TEST_CASE("a malformed number on the command line exits 2 with one line", "[cli]") {
    const Sandbox box;
    for (const char* arguments : {"solve --nu abc", "solve --states 2.5", "sweep --nu-steps many"}) {
        INFO(arguments);
        const Run run = box.run(arguments);
        CHECK(run.exit_code == 2);
        check_one_error_line(run);
    }
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("equibal --version prints the version and exits 0", "[cli]") {
    const Sandbox box;
    const Run run = box.run("--version");
    CHECK(run.exit_code == 0);
    CHECK(run.out == std::string("equibal ") + EQUIBAL_VERSION + "\n");
}

TEST_CASE("equibal --help works on every level and exits 0", "[cli]") {
    const Sandbox box;
    const Run top = box.run("--help");
    CHECK(top.exit_code == 0);
    CHECK_THAT(top.out, Contains("solve") && Contains("sweep"));
    const Run solve = box.run("solve --help");
    CHECK(solve.exit_code == 0);
    CHECK_THAT(solve.out, Contains("--out") && Contains("--nu") && Contains("--states"));
    const Run sweep = box.run("sweep --help");
    CHECK(sweep.exit_code == 0);
    CHECK_THAT(sweep.out, Contains("--nu-steps"));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("an unknown option exits 2 with one line", "[cli]") {
    const Sandbox box;
    const Run run = box.run("solve --bogus");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK_THAT(run.err, Contains("--bogus"));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("no subcommand, or an unknown one, exits 2", "[cli]") {
    const Sandbox box;
    const Run none = box.run("");
    CHECK(none.exit_code == 2);
    check_one_error_line(none);
    const Run unknown = box.run("solv");
    CHECK(unknown.exit_code == 2);
    check_one_error_line(unknown);
}

TEST_CASE("a missing mechanism file exits 2 naming it", "[cli]") {
    const Sandbox box;
    const Run run = box.run("solve absent.toml");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK(run.err == "equibal: error: absent.toml: no such file\n");
}

TEST_CASE("solve --out an existing regular file exits 2 naming it and leaves it alone", "[cli]") {
    const Sandbox box;
    box.write("taken", "not a folder\n");
    const Run run = box.run("solve --out taken");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK_THAT(run.err, Contains("taken") && Contains("not a folder"));
    CHECK(read_text(box.path("taken")) == "not a folder\n");
    const Run below = box.run("solve --out taken/inside");
    CHECK(below.exit_code == 2);
    check_one_error_line(below);
    CHECK_THAT(below.err, Contains("taken/inside"));
}

TEST_CASE("solve --out writes where it is told, and nowhere else", "[cli]") {
    const Sandbox box;
    REQUIRE(box.run("solve -o deep/er/results").exit_code == 0);
    CHECK(fs::exists(box.path("deep/er/results/results.json")));
    CHECK(fs::exists(box.path("deep/er/results/curves.csv")));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("sweep --nu-steps 5 writes pareto.csv with nu = 0, 0.25, ..., 1", "[cli]") {
    const Sandbox box;
    const Run run = box.run("sweep --nu-steps 5");
    REQUIRE(run.exit_code == 0);
    const std::vector<std::string> lines = lines_of(read_text(box.path("output/paper/pareto.csv")));
    REQUIRE(lines.size() == 6);
    CHECK(lines[0] ==
          "nu,objective,rms_force_coefficient,rms_torque_coefficient,reduction_torque_percent,"
          "reduction_force_x_percent,reduction_force_y_percent,r1,xC1,yC1,r2,xC2,yC2");
    const char* nus[] = {"0,", "0.25,", "0.5,", "0.75,", "1,"};
    for (std::size_t k = 0; k < 5; ++k) CHECK_THAT(lines[k + 1], StartsWith(nus[k]));
    // The middle point is the solve of nu = 0.5: the same objective as the paper's case.
    std::istringstream row(lines[3]);
    std::string nu, objective;
    std::getline(row, nu, ',');
    std::getline(row, objective, ',');
    CHECK(std::stod(objective) == Approx(3.34996).margin(1e-5));
    CHECK_FALSE(fs::exists(box.path("output/paper/results.json")));
}

TEST_CASE("sweep rejects fewer than 2 values of nu", "[cli]") {
    const Sandbox box;
    const Run run = box.run("sweep --nu-steps 1");
    CHECK(run.exit_code == 2);
    check_one_error_line(run);
    CHECK_THAT(run.err, Contains("--nu-steps"));
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("solve examples/offset.toml balances an offset slider-crank", "[cli]") {
    const Sandbox box;
    const Run run = box.run(fmt::format("solve '{}'", example("offset.toml")));
    REQUIRE(run.exit_code == 0);
    const nlohmann::json r = read_json(box.path("output/offset/results.json"));
    CHECK(r["name"] == "offset");
    CHECK(r["mechanism"]["slider_mass_kg"].get<double>() == 0.5);
    CHECK(r["mechanism"]["slider_line_point_m"][1].get<double>() == 0.05);
    CHECK(r["balanced"]["objective"].get<double>() < r["initial"]["objective"].get<double>());
    // The offset breaks the symmetry about the slide line: the optimum leaves the links' axes.
    CHECK(std::abs(r["balanced"]["z"][2].get<double>()) > 1e-3);
    CHECK(std::abs(r["balanced"]["z"][5].get<double>()) > 1e-3);
}

TEST_CASE("solve examples/heavy_slider.toml balances the shaking moment fully", "[cli]") {
    const Sandbox box;
    const Run run = box.run(fmt::format("solve '{}'", example("heavy_slider.toml")));
    REQUIRE(run.exit_code == 0);
    const nlohmann::json r = read_json(box.path("output/heavy_slider/results.json"));
    CHECK(r["mechanism"]["slider_mass_kg"].get<double>() == 4.0);
    CHECK(r["reduction_percent"]["torque"].get<double>() > 99.9);
    CHECK(r["reduction_percent"]["force_x"].get<double>() < r["reduction_percent"]["force_y"].get<double>());
}
