// Issue 7, the outputs and the command line: files replaced as one transaction (a file that cannot be
// replaced, concurrent runs, interrupted runs), empty arguments, standard input, and nothing written on refusal.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "io/output_transaction.hpp"
#include "io/results.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using equibal::io::OutputError;
using equibal::io::OutputTransaction;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Every entry below `folder`, as paths relative to it, sorted.
std::vector<std::string> tree(const fs::path& folder) {
    std::vector<std::string> out;
    for (const auto& entry : fs::recursive_directory_iterator(folder))
        out.push_back(fs::relative(entry.path(), folder).string());
    std::sort(out.begin(), out.end());
    return out;
}

struct Run {
    int exit_code;
    std::string out, err;
};

// A fresh folder; `run` executes equibal there through the shell.
class Sandbox {
public:
    Sandbox() {
        std::random_device device;
        root_ = fs::temp_directory_path() / fmt::format("equibal-test-robust-{:08x}{:08x}", device(), device());
        fs::create_directories(work());
    }
    ~Sandbox() {
        std::error_code ignored;
        std::system(fmt::format("chattr -R -i '{}' 2>/dev/null", root_.string()).c_str());
        fs::remove_all(root_, ignored);
    }
    Sandbox(const Sandbox&) = delete;
    Sandbox& operator=(const Sandbox&) = delete;

    fs::path work() const { return root_ / "work"; }
    fs::path path(const std::string& relative) const { return work() / relative; }
    Run run(const std::string& arguments, const std::string& stdin_file = "/dev/null") const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const std::string command = fmt::format("cd '{}' && '{}' {} < '{}' > '{}' 2> '{}'", work().string(),
                                                EQUIBAL_EXECUTABLE, arguments, stdin_file, out.string(), err.string());
        const int status = std::system(command.c_str());
        const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status;
        return {code, read_text(out), read_text(err)};
    }

private:
    fs::path root_;
};

std::string example(const std::string& name) { return read_text(fs::path(EQUIBAL_SOURCE_DIR) / "examples" / name); }

// The paper's case at `rpm` and named `name`: each run of these writes different curves.
std::string paper_at(double rpm, const std::string& name, int states = 37) {
    std::string text = example("paper.toml");
    text.replace(text.find("name = \"paper\""), 14, fmt::format("name = \"{}\"", name));
    text.replace(text.find("speed_rpm = 500.0"), 17, fmt::format("speed_rpm = {}", rpm));
    text.replace(text.find("states = 361"), 12, fmt::format("states = {}", states));
    return text;
}

// curves.csv and results.json in `folder` come from the same run: each row of the CSV is the JSON's curves.
bool same_run(const fs::path& folder) {
    const nlohmann::json r = nlohmann::json::parse(read_text(folder / "results.json"));
    std::istringstream csv(read_text(folder / "curves.csv"));
    std::string line;
    std::getline(csv, line);  // header
    for (std::size_t j = 0; std::getline(csv, line); ++j) {
        const double torque = std::stod(line.substr(line.find(',') + 1));
        if (j >= r["curves"]["initial"]["torque"].size() || torque != r["curves"]["initial"]["torque"][j].get<double>())
            return false;
    }
    return true;
}

bool make_immutable(const fs::path& file) {
    return std::system(fmt::format("chattr +i '{}' 2>/dev/null", file.string()).c_str()) == 0;
}

}  // namespace

TEST_CASE("a file that cannot be replaced leaves every file of the earlier result as it was", "[robust][output]") {
    const Sandbox box;
    write_text(box.path("a.toml"), paper_at(500.0, "a"));
    write_text(box.path("b.toml"), paper_at(900.0, "b"));
    REQUIRE(box.run("solve a.toml --out shared").exit_code == 0);
    const std::string results = read_text(box.path("shared/results.json")),
                      curves = read_text(box.path("shared/curves.csv"));
    if (!make_immutable(box.path("shared/curves.csv"))) {
        WARN("chattr +i is not available here (not root, or a file system without it): fault injection skipped");
        return;
    }
    // Issue 7: this run exited 2 but had already replaced results.json.
    const Run run = box.run("solve b.toml --out shared");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, StartsWith("equibal: error: ") && Contains("curves.csv"));
    CHECK(read_text(box.path("shared/results.json")) == results);
    CHECK(read_text(box.path("shared/curves.csv")) == curves);
    CHECK(tree(box.path("shared")) == std::vector<std::string>{"curves.csv", "results.json"});
}

TEST_CASE("concurrent runs into one folder leave all files of one run", "[robust][output]") {
    const Sandbox box;
    constexpr int kRuns = 8;
    std::string commands;
    for (int k = 0; k < kRuns; ++k) {
        // Full-size results (1 MB of JSON each), so that the runs overlap while they write.
        write_text(box.path(fmt::format("m{}.toml", k)), paper_at(100.0 * (k + 1), fmt::format("m{}", k), 361));
        commands += fmt::format("'{}' solve m{}.toml --out shared > /dev/null 2>&1 & ", EQUIBAL_EXECUTABLE, k);
    }
    // Issue 7: in about 1 round in 10, results.json of one run and curves.csv of another.
    for (int round = 0; round < 20; ++round) {
        INFO("round " << round);
        REQUIRE(std::system(fmt::format("cd '{}' && {} wait", box.work().string(), commands).c_str()) == 0);
        CHECK(same_run(box.path("shared")));
        CHECK(tree(box.path("shared")) == std::vector<std::string>{"curves.csv", "results.json"});
    }
}

TEST_CASE("an interrupted run's staging folder and temporaries are removed by the next run", "[robust][output]") {
    const Sandbox box;
    const fs::path folder = box.path("out");
    write_text(box.path("a.toml"), paper_at(500.0, "a"));
    REQUIRE(box.run("solve a.toml --out out").exit_code == 0);
    const std::string results = read_text(folder / "results.json");

    // A process killed with files staged: its staging folder stays, unlocked, until the next transaction.
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        OutputTransaction t(folder);
        t.add("results.json", "staged, never committed\n");
        t.add("frames/frame_0000.png", "png");
        ::raise(SIGKILL);
    }
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    REQUIRE(WIFSIGNALED(status));
    CHECK(tree(folder).size() > 2);  // the abandoned staging folder
    CHECK(read_text(folder / "results.json") == results);
    // equibal 0.1's temporaries of a run stopped by SIGTERM.
    write_text(folder / ".results.json.0123456789abcdef.tmp", "{");
    write_text(folder / ".curves.csv.fedcba9876543210.tmp", "x");
    write_text(folder / ".notes.tmp", "not ours: stays");

    REQUIRE(box.run("solve a.toml --out out").exit_code == 0);
    CHECK(tree(folder) == std::vector<std::string>{".notes.tmp", "curves.csv", "results.json"});
}

TEST_CASE("a commit killed half-way is rolled back by the next transaction from its journal", "[robust][output]") {
    const Sandbox box;
    const fs::path folder = box.path("out");
    fs::create_directories(folder);
    write_text(folder / "results.json", "old results\n");
    write_text(folder / "curves.csv", "old curves\n");
    // What commit() leaves when killed after renaming results.json and before curves.csv and pareto.csv:
    // every old file linked into previous/, the journal, results.json replaced.
    const fs::path staging = folder / ".equibal-staging-00000000000000aa";
    fs::create_directories(staging / "files");
    fs::create_directories(staging / "previous");
    fs::create_hard_link(folder / "results.json", staging / "previous" / "results.json");
    fs::create_hard_link(folder / "curves.csv", staging / "previous" / "curves.csv");
    fs::remove(folder / "results.json");
    write_text(folder / "results.json", "new results\n");
    write_text(folder / "pareto.csv", "new pareto\n");  // a new file, already renamed in
    write_text(staging / "files" / "curves.csv", "new curves\n");
    // The journal names each file with the inode of the file the commit renamed in and of the old one
    // (issue 14: so that a roll-back touches only what the commit itself did).
    const auto inode = [](const fs::path& p) {
        struct stat s {};
        REQUIRE(::lstat(p.c_str(), &s) == 0);
        return static_cast<unsigned long long>(s.st_ino);
    };
    write_text(staging / "journal",
               fmt::format("equibal journal 2\nR {} {} results.json\nR {} 0 pareto.csv\nR {} {} curves.csv\n",
                           inode(folder / "results.json"), inode(staging / "previous" / "results.json"),
                           inode(folder / "pareto.csv"), inode(staging / "files" / "curves.csv"),
                           inode(staging / "previous" / "curves.csv")));

    equibal::io::write_files(folder, {{"other.txt", "other\n"}});
    CHECK(read_text(folder / "results.json") == "old results\n");
    CHECK(read_text(folder / "curves.csv") == "old curves\n");
    CHECK(tree(folder) == std::vector<std::string>{"curves.csv", "other.txt", "results.json"});
}

TEST_CASE("a staging folder whose owner is alive is left alone, and both transactions commit", "[robust][output]") {
    const Sandbox box;
    const fs::path folder = box.path("out");
    OutputTransaction first(folder);
    first.add("frames/frame_0000.png", "first png");
    first.add("results.json", "first\n");
    equibal::io::write_files(folder, {{"results.json", "second\n"}, {"curves.csv", "second\n"}});
    CHECK(read_text(folder / "results.json") == "second\n");
    first.commit();
    CHECK(read_text(folder / "results.json") == "first\n");
    CHECK(read_text(folder / "frames" / "frame_0000.png") == "first png");
    CHECK(read_text(folder / "curves.csv") == "second\n");  // not named by the first: it stays
    CHECK(tree(folder) == std::vector<std::string>{"curves.csv", "frames", "frames/frame_0000.png", "results.json"});
}

TEST_CASE("a transaction takes files in subfolders and moved files, and leaves nothing when dropped",
          "[robust][output]") {
    const Sandbox box;
    const fs::path folder = box.path("a") / "b" / "c";
    {
        OutputTransaction dropped(folder);
        dropped.add("frames/frame_0000.png", "png");
        write_text(dropped.scratch_folder() / "video.mp4", "mp4");
        dropped.add_file("animation.mp4", dropped.scratch_folder() / "video.mp4");
    }                                        // never committed
    CHECK_FALSE(fs::exists(box.path("a")));  // issue 7: a failed --out a/b/c left a/b behind

    OutputTransaction t(folder);
    t.add("frames/frame_0000.png", "png 0");
    t.add("frames/frame_0001.png", "png 1");
    write_text(box.work() / "outside.mp4", "mp4");
    t.add_file("animation.mp4", box.work() / "outside.mp4");
    t.commit();
    CHECK(tree(folder) ==
          std::vector<std::string>{"animation.mp4", "frames", "frames/frame_0000.png", "frames/frame_0001.png"});
    CHECK(read_text(folder / "animation.mp4") == "mp4");
    CHECK_FALSE(fs::exists(box.work() / "outside.mp4"));

    // A file in the way of a subfolder fails before anything changes.
    write_text(folder / "plots", "a file");
    OutputTransaction blocked(folder);
    blocked.add("animation.mp4", "new");
    blocked.add("plots/figure.png", "png");
    CHECK_THROWS_AS(blocked.commit(), OutputError);
    CHECK(read_text(folder / "animation.mp4") == "mp4");
    CHECK_THROWS_AS(OutputTransaction(folder).add("../escape", "x"), OutputError);
}

TEST_CASE("a failed --out a/b/<name too long> leaves no folder behind", "[robust][output]") {
    const Sandbox box;
    const Run run = box.run(fmt::format("solve --states 9 --out a/b/{}", std::string(300, 'c')));
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, StartsWith("equibal: error: "));
    CHECK_FALSE(fs::exists(box.path("a")));
    // The writer itself, past that early check: the folders it made on the way are removed again.
    CHECK_THROWS_AS(equibal::io::write_files(box.path("x") / "y" / std::string(300, 'c'), {{"results.json", "{}"}}),
                    OutputError);
    CHECK_FALSE(fs::exists(box.path("x")));
}

TEST_CASE("empty arguments are refused, and - reads the mechanism from standard input", "[robust][cli]") {
    const Sandbox box;
    for (const char* arguments :
         {"solve ''", "solve --nu ''", "solve --states ''", "solve --out ''", "sweep ''", "sweep --nu-steps ''"}) {
        INFO(arguments);
        const Run run = box.run(arguments);
        CHECK(run.exit_code == 2);
        CHECK_THAT(run.err, StartsWith("equibal: error: ") && Contains("empty"));
    }
    CHECK(tree(box.work()).empty());

    std::string text = paper_at(500.0, "x");
    text.erase(text.find("name = \"x\""), 10);  // no name: named "stdin"
    write_text(box.path("../input.toml"), text);
    const Run run = box.run("solve -", box.path("../input.toml").string());
    CHECK(run.exit_code == 0);
    CHECK_THAT(run.out, Contains("from standard input"));
    CHECK(nlohmann::json::parse(read_text(box.path("output/stdin/results.json")))["name"] == "stdin");
}

TEST_CASE("refused inputs exit 2 with one line naming the file and the key, and write nothing", "[robust][cli]") {
    const Sandbox box;
    std::string text = example("paper.toml");
    text.replace(text.find("crank = 1.64346901"), 18, "crank = 1e200");
    write_text(box.path("heavy\x1b[0m.toml"), text);
    const Run run = box.run("solve 'heavy\x1b[0m.toml'");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Contains("heavy\\x1b[0m.toml:") && Contains("mass.crank"));
    CHECK(run.err.find('\x1b') == std::string::npos);
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK(tree(box.work()) == std::vector<std::string>{"heavy\x1b[0m.toml"});
}

TEST_CASE("a permission error on a parent folder names its reason, not that the file is missing", "[robust][cli]") {
    const Sandbox box;
    fs::create_directories(box.path("locked"));
    write_text(box.path("locked/case.toml"), example("paper.toml"));
    fs::permissions(box.path("locked"), fs::perms::none);
    // Root reads through any permission: run as nobody then, from a copy of the binary nobody can reach.
    std::string as_user;
    fs::path binary = EQUIBAL_EXECUTABLE;
    if (::geteuid() == 0) {
        if (std::system("command -v setpriv > /dev/null 2>&1") != 0) {
            WARN("setpriv (util-linux) is missing: cannot drop root's permissions, test skipped");
            return;
        }
        binary = box.work() / ".." / "equibal";
        fs::copy_file(EQUIBAL_EXECUTABLE, binary);
        as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    }
    const fs::path err = box.work() / ".." / "permission.txt";
    const std::string command = fmt::format("cd '{}' && {}'{}' solve locked/case.toml > /dev/null 2> '{}'",
                                            box.work().string(), as_user, binary.string(), err.string());
    const int status = std::system(command.c_str());
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 2));
    CHECK_THAT(read_text(err), Contains("locked/case.toml: cannot open: Permission denied"));
    fs::permissions(box.path("locked"), fs::perms::owner_all);
}
