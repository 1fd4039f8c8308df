// End to end: `equibal plot` and the figure of `equibal sweep`, their files, identical bytes from two runs,
// and bad options refused with one line, exit code 2 and nothing written.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

struct Run {
    int exit_code;
    std::string out, err;
};

class Folder {
public:
    Folder() {
        std::random_device device;
        root_ = fs::temp_directory_path() / ("equibal-test-plot-" + std::to_string(device()) + std::to_string(device()));
        fs::create_directories(root_ / "work");
    }
    ~Folder() {
        std::error_code ignored;
        fs::remove_all(root_, ignored);
    }
    Folder(const Folder&) = delete;
    Folder& operator=(const Folder&) = delete;
    fs::path work() const { return root_ / "work"; }

    Run run(const std::string& arguments) const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const std::string command = "cd '" + work().string() + "' && '" EQUIBAL_EXECUTABLE "' " + arguments + " > '" + out.string() +
                                    "' 2> '" + err.string() + "'";
        const int status = std::system(command.c_str());
        return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status, read_bytes(out), read_bytes(err)};
    }

private:
    fs::path root_;
};

std::set<std::string> files_in(const fs::path& folder) {
    std::set<std::string> names;
    if (fs::exists(folder))
        for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
    return names;
}

}  // namespace

TEST_CASE("plot: writes every figure in every format, fig3.tex and curves.csv, the same bytes twice", "[cli][plot]") {
    Folder folder;
    const Run first = folder.run("plot --out a");
    INFO(first.err);
    REQUIRE(first.exit_code == 0);
    const Run second = folder.run("plot --out b");
    REQUIRE(second.exit_code == 0);
    std::set<std::string> expected = {"fig3.tex", "curves.csv"};
    for (const char* name : {"fig3", "fig3a_torque", "fig3b_force_x", "fig3c_force_y", "motor_torque", "shaking_force_polar",
                             "centre_of_mass", "joint_loads", "coefficients", "mechanism"})
        for (const char* ext : {".pdf", ".svg", ".png"}) expected.insert(std::string(name) + ext);
    CHECK(files_in(folder.work() / "a") == expected);
    for (const std::string& name : expected) {
        INFO(name);
        CHECK(read_bytes(folder.work() / "a" / name) == read_bytes(folder.work() / "b" / name));
    }
}

TEST_CASE("plot: --format, --size and --dpi choose the files and their size", "[cli][plot]") {
    Folder folder;
    const Run run = folder.run("plot --out x --format png --size ieee --dpi 150");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const std::set<std::string> names = files_in(folder.work() / "x");
    CHECK(names.count("fig3.png") == 1);
    CHECK(names.count("fig3.pdf") == 0);
    CHECK(names.count("fig3.svg") == 0);
    const std::string png = read_bytes(folder.work() / "x" / "fig3.png");
    REQUIRE(png.size() > 24);
    const auto byte = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(png[i])); };
    const unsigned width = byte(16) << 24 | byte(17) << 16 | byte(18) << 8 | byte(19);  // IHDR, the first chunk
    CHECK(width == 1075);  // IEEE's 182 mm at 150 dpi: 182 / 25.4 * 150 = 1074.8
}

TEST_CASE("plot: bad options exit 2 with one line and write nothing", "[cli][plot]") {
    Folder folder;
    for (const char* options : {"--size a4", "--format pdf,gif", "--format ''", "--dpi 0", "--dpi 100000", "--pose 400",
                                "--dpi many"}) {
        INFO(options);
        const Run run = folder.run(std::string("plot --out x ") + options);
        CHECK(run.exit_code == 2);
        CHECK(run.err.rfind("equibal: error: ", 0) == 0);
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
        CHECK_FALSE(fs::exists(folder.work() / "x"));
    }
    const Run missing = folder.run("plot no_such_file.toml --out x");
    CHECK(missing.exit_code == 2);
    CHECK_FALSE(fs::exists(folder.work() / "x"));
}

TEST_CASE("sweep: writes pareto.pdf, pareto.svg and pareto.png beside pareto.csv", "[cli][sweep]") {
    Folder folder;
    const Run run = folder.run("sweep --out s --nu-steps 3 --states 91");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const std::set<std::string> names = files_in(folder.work() / "s");
    for (const char* name : {"pareto.csv", "pareto.pdf", "pareto.svg", "pareto.png"}) CHECK(names.count(name) == 1);
}
