// Issue 14 end to end: every value that can only fail late is checked before the work (a folder that cannot
// be written, a frames symlink, a request above --max-output), `run` reads its input once (a FIFO), a GIF
// above 100 fps is made, a GL library that crashes is one line and exit 1, report.pdf's tables continue
// over pages, and the cosmetic cases (a long name in the footer, SOURCE_DATE_EPOCH out of range, a C1
// control in a name, a flat resolution's GIF). Issue 21 at the end: a file nested deep, a planted staging
// folder nested deep, -o at a dangling symlink, a results.json that cannot be replaced, Mesa's shader cache.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "report_support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
namespace fs = std::filesystem;

namespace {

// The shared helpers (report_support.hpp) under the names this file uses.
std::string read_text(const fs::path& path) { return equibal::test::read_bytes(path); }
void write_text(const fs::path& path, const std::string& text) { equibal::test::write_bytes(path, text); }

int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

struct Run {
    int exit_code;
    std::string out, err;
};

class Box {
public:
    Box() {
        std::random_device device;
        root_ = fs::temp_directory_path() / fmt::format("equibal-test-limits-{:08x}{:08x}", device(), device());
        fs::create_directories(root_ / "work");
    }
    ~Box() {
        std::error_code ignored;
        std::system(fmt::format("chattr -R -i '{}' 2>/dev/null", root_.string()).c_str());
        fs::remove_all(root_, ignored);
    }
    Box(const Box&) = delete;
    Box& operator=(const Box&) = delete;
    fs::path path(const std::string& relative) const { return root_ / "work" / relative; }
    // A shell command in the working folder, with $EQUIBAL the program; its stdout and stderr.
    Run shell(const std::string& command) const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const int status =
            std::system(fmt::format("cd '{}' && export EQUIBAL='{}' && ( {} ) < /dev/null > '{}' 2> '{}'",
                                    path("").string(), EQUIBAL_EXECUTABLE, command, out.string(), err.string())
                            .c_str());
        // The shell reports a child killed by a signal as 128 + the signal.
        return {WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status, read_text(out), read_text(err)};
    }
    // equibal with `arguments`, `environment` (assignments, or a wrapper such as "timeout 3") before it.
    Run run(const std::string& arguments, const std::string& environment = "") const {
        return shell(fmt::format("{} \"$EQUIBAL\" {}", environment, arguments));
    }

private:
    fs::path root_;
};

void check_refused_up_front(const Run& run, const std::string& what) {
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, StartsWith("equibal: error: ") && Contains(what));
    // One line and no progress line: the refusal came before the solve (timing it flaked under load).
    CHECK(count_lines(run.err) == 1);
    CHECK(run.err.find("balancing the mechanism") == std::string::npos);
}

std::string paper_named(const std::string& name, const std::string& extra = "") {
    std::string text = read_text(fs::path(EQUIBAL_SOURCE_DIR) / "examples" / "paper.toml");
    text.replace(text.find("name = \"paper\""), 14, "name = \"" + name + "\"");
    return text + extra;
}

}  // namespace

TEST_CASE("requests above --max-output are refused before any work, and long ones print an estimate",
          "[cli][limits]") {
    const Box box;
    // Issue 14: 84 minutes and tens of gigabytes, nothing said up front.
    const Run huge = box.run("animate --resolution 7680x4320 --frames 3600 --gif-width 7680 --out a");
    check_refused_up_front(huge, "--max-output");
    CHECK_THAT(huge.err, Contains("--frames") && Contains("2.0 GB"));
    CHECK_FALSE(fs::exists(box.path("a")));
    const Run states = box.run("solve --states 100000 --max-output 100MB --out s");
    check_refused_up_front(states, "--max-output");
    CHECK_THAT(states.err, Contains("--states") && Contains("100 MB"));
    // Below the limit but long: the estimate on stderr before the work (stopped after 3 s: the test does not
    // wait for the work itself).
    const Run long_solve = box.run("solve --states 100000 --nu 0.5 --out s2 --max-output 1GB", "timeout 3");
    CHECK_THAT(long_solve.err, StartsWith("equibal: estimate: 100000 states: about") && Contains("written"));
}

TEST_CASE("a folder that cannot be written and a frames symlink are refused before any work", "[cli][limits]") {
    const Box box;
    fs::create_directories(box.path("elsewhere"));
    fs::create_directories(box.path("out"));
    fs::create_directory_symlink("../elsewhere", box.path("out/frames"));
    check_refused_up_front(box.run("animate --out out"), "symlink");
    check_refused_up_front(box.run("run --frames --out out"), "symlink");
    CHECK(fs::is_empty(box.path("elsewhere")));

    fs::create_directories(box.path("locked"));
    if (std::system(fmt::format("chattr +i '{}' 2>/dev/null", box.path("locked").string()).c_str()) != 0) {
        WARN("chattr +i is not available here: the read-only folder case is skipped");
        return;
    }
    check_refused_up_front(box.run("animate --out locked"), "cannot be written");
    check_refused_up_front(box.run("run --out locked"), "cannot be written");
    check_refused_up_front(box.run("plot --out locked/sub"), "cannot be written");
}

TEST_CASE("run reads a FIFO once and echoes the bytes it computed", "[cli][limits][run]") {
    const Box box;
    write_text(box.path("one.toml"), paper_named("first", "# marker-one\n"));
    write_text(box.path("two.toml"), paper_named("second", "# marker-two\n"));
    REQUIRE(::mkfifo(box.path("fifo").c_str(), 0600) == 0);
    // Issue 14: `run FIFO` hung (it read the file twice); fed two files it computed one and echoed the other.
    // The second writer waits for a reader that, now, never comes: the last command lets it go.
    const Run run = box.shell(
        "timeout 60 \"$EQUIBAL\" run --no-animation --states 19 --nu-steps 3 --out r fifo & pid=$!; "
        "cat one.toml > fifo; (cat two.toml > fifo &); wait $pid; code=$?; timeout 5 cat fifo > /dev/null; exit $code");
    REQUIRE(run.exit_code == 0);
    const std::string html = read_text(box.path("r/report.html"));
    CHECK_THAT(html, Contains("marker-one"));
    CHECK(html.find("marker-two") == std::string::npos);
    CHECK_THAT(read_text(box.path("r/results.json")), Contains("\"name\": \"first\""));
}

TEST_CASE("a GIF above 100 fps is made (frames under 2 cs apart are left out), its delays adding up",
          "[cli][limits][animation]") {
    const Box box;
    const Run run = box.run("animate -q --fps 101 --frames 30 --resolution 320x180 --gif-width 160 --out g");
    REQUIRE(run.exit_code == 0);
    const std::string out =
        box.shell("ffprobe -v error -count_frames -show_entries stream=nb_read_frames,duration -of default=nw=1 "
                  "g/animation.gif")
            .out;
    // 30 frames at 101 fps last 0.297 s: 30 cs in 2-cs steps, 15 frames shown.
    CHECK_THAT(out, Contains("duration=0.300000") && Contains("nb_read_frames=15"));
    CHECK(fs::exists(box.path("g/frames/frame_0029.png")));
}

TEST_CASE("an OpenGL library that crashes making a context is one line and exit 1 under every --gl",
          "[cli][limits][gl]") {
    const Box box;
    for (const char* gl : {"osmesa", "auto", "egl"}) {
        INFO("--gl " << gl);
        // Issue 14: SIGSEGV inside libOSMesa's OSMesaCreateContextAttribs (exit 139).
        const Run run = box.run(fmt::format("animate --gl {} --frames 4 --resolution 320x180 --gif-width 160 --out g", gl),
                                "GALLIUM_DRIVER=nonexistent");
        CHECK(run.exit_code == 1);
        CHECK_THAT(run.err, StartsWith("equibal: error: --gl "));
        CHECK(count_lines(run.err) == 1);
        CHECK_FALSE(fs::exists(box.path("g")));
    }
}

TEST_CASE("report.pdf's Table 4 has every row over pages, and its footer keeps a long name on the page",
          "[cli][limits][report]") {
    const Box box;
    const std::string name = std::string(200, 'n') + std::string(27, 'm') + "\xc3\xa9";  // 229 bytes
    write_text(box.path("long.toml"), paper_named(name));
    for (int steps : {61, 101}) {
        INFO(steps << " values of nu");
        const Run run = box.run(fmt::format("run -q --no-animation --states 19 --nu-steps {} --out r{} long.toml", steps, steps));
        REQUIRE(run.exit_code == 0);
        const std::string pdf_text = box.shell(fmt::format("pdftotext -raw r{}/report.pdf -", steps)).out;
        const std::size_t begin = pdf_text.find("Table 4. "), end = pdf_text.find("The last three columns", begin);
        REQUIRE(begin != std::string::npos);
        REQUIRE(end != std::string::npos);
        // Each row starts with its nu, 0 ... 1 in steps of 1 / (steps - 1), then the objective (a number or
        // "≈ 0"); the header, the "continued" lines and the footers do not.
        const std::regex row("\n(0|1|0\\.[0-9]+) (\u2248 0|[0-9][0-9.e+-]*) ");
        const std::string table = pdf_text.substr(begin, end - begin);
        const auto rows = std::distance(std::sregex_iterator(table.begin(), table.end(), row), std::sregex_iterator());
        CHECK(rows == steps);  // before issue 14: 48 of 61
        CHECK_THAT(table, Contains("(continued)"));
        // The footer: the name cut with an ellipsis, the page number still there.
        CHECK_THAT(pdf_text, Contains("Dynamic balancing of nnnnnnnnnn"));
    }
    const std::string bbox = box.shell("pdftotext -bbox r61/report.pdf - 2>/dev/null").out;
    // Every word's right edge within the A4 page's width (595.28 pt) less its margin.
    const std::regex word("xMax=\"([0-9.]+)\"");
    double rightmost = 0.0;
    for (auto it = std::sregex_iterator(bbox.begin(), bbox.end(), word); it != std::sregex_iterator(); ++it)
        rightmost = std::max(rightmost, std::stod((*it)[1].str()));
    CHECK(rightmost > 400.0);
    CHECK(rightmost < 560.0);
}

TEST_CASE("SOURCE_DATE_EPOCH out of range is a warning and no date, and a C1 control in a name is refused",
          "[cli][limits]") {
    const Box box;
    for (const char* epoch : {"99999999999999999999", "253402300800", "12abc"}) {
        INFO("SOURCE_DATE_EPOCH=" << epoch);
        const Run run = box.run("plot --format pdf --out p", fmt::format("SOURCE_DATE_EPOCH={}", epoch));
        REQUIRE(run.exit_code == 0);
        CHECK_THAT(run.err, Contains("equibal: warning: SOURCE_DATE_EPOCH"));
        CHECK(read_text(box.path("p/fig3.pdf")).find("/CreationDate") == std::string::npos);
    }
    const Run dated = box.run("plot --format pdf --out q", "SOURCE_DATE_EPOCH=253402300799");
    REQUIRE(dated.exit_code == 0);
    CHECK(dated.err.find("warning") == std::string::npos);
    CHECK_THAT(read_text(box.path("q/fig3.pdf")), Contains("/CreationDate (99991231235959"));

    // U+009B is CSI to a terminal: refused in a name, and escaped where a message quotes it.
    write_text(box.path("c1.toml"), paper_named("a\xc2\x9b" "2J"));
    const Run c1 = box.run("solve c1.toml --out c");
    CHECK(c1.exit_code == 2);
    CHECK_THAT(c1.err, Contains("name") && Contains("\\u009b"));
    CHECK(c1.err.find("\xc2\x9b") == std::string::npos);
}

TEST_CASE("a flat resolution gets a GIF at least 64 px high", "[cli][limits][animation]") {
    const Box box;
    const Run run = box.run("animate -q --frames 2 --resolution 7680x64 --out w");
    REQUIRE(run.exit_code == 0);
    const std::string size = box.shell("ffprobe -v error -show_entries stream=width,height -of csv=p=0 w/animation.gif").out;
    CHECK(size == "7680,64\n");  // before issue 14: 640,5
}

TEST_CASE("a missing italic face of Latin Modern stops run before the work", "[cli][limits][report]") {
    const Box box;
    // fontconfig told to reject every Latin Modern Roman italic file: it then answers the italic with the
    // regular face, which report.html's fonts refuse. Before issue 14 that came after all the computing.
    write_text(box.path("noitalic.conf"),
               "<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n<fontconfig>\n"
               "  <include ignore_missing=\"yes\">/etc/fonts/fonts.conf</include>\n"
               "  <selectfont><rejectfont><glob>*lmroman*italic*</glob></rejectfont></selectfont>\n</fontconfig>\n");
    const Run run = box.run("run --out r", fmt::format("FONTCONFIG_FILE='{}'", box.path("noitalic.conf").string()));
    CHECK(run.exit_code != 0);
    CHECK_THAT(run.err, Contains("equibal: error: font \"Latin Modern Roman\" (italic"));
    CHECK(run.err.find("balancing the mechanism") == std::string::npos);  // the solve never began
    CHECK_FALSE(fs::exists(box.path("r")));
}

// ---------------------------------------------------------------------------------------------------------
// Issue 21: inputs that crashed (a file nested deep, a deep planted staging folder) or that were refused only
// after the work (-o at a dangling symlink, a results.json that cannot be replaced), and files written
// outside the output folder (Mesa's shader cache).

namespace {

std::string repeated(const std::string& piece, std::size_t n, const std::string& separator = "") {
    std::string text;
    for (std::size_t i = 0; i < n; ++i) text += (i ? separator : "") + piece;
    return text;
}

// Everything under `folder`, folders included (a staging folder left behind shows), with each file's bytes.
std::map<std::string, std::string> listing(const fs::path& folder) {
    std::map<std::string, std::string> entries;
    if (!fs::exists(folder)) return entries;
    for (const auto& entry : fs::recursive_directory_iterator(folder))
        entries[fs::relative(entry.path(), folder).string()] = entry.is_directory() ? "/" : read_text(entry.path());
    return entries;
}

// A folder holding an earlier run's results.
void earlier_results(const Box& box, const std::string& folder) {
    fs::create_directories(box.path(folder));
    write_text(box.path(folder + "/results.json"), "{\"earlier\": true}\n");
    write_text(box.path(folder + "/curves.csv"), "earlier\n");
}

}  // namespace

TEST_CASE("a file nested 35000 levels deep is one line and exit 2 from every command, nothing written",
          "[cli][limits][toml]") {
    const Box box;
    // Issue 21: the first two were exit 139 (the stack overflowed inside toml++) from every command.
    const std::vector<std::pair<std::string, std::string>> deep = {
        {"header.toml", "[" + repeated("a", 35000, ".") + "]\n"},
        {"dotted.toml", repeated("a", 35000, ".") + " = 1\n"},
        {"inline.toml", "x = {" + repeated("a", 35000, ".") + " = 1}\n"},
        {"arrays.toml", "x = " + repeated("[", 35000) + "1" + repeated("]", 35000) + "\n"},
        {"tables.toml", "[[" + repeated("a", 35000, ".") + "]]\n"},
    };
    earlier_results(box, "out");
    const auto before = listing(box.path("out"));
    for (const auto& [file, text] : deep) {
        write_text(box.path(file), text);
        for (const std::string& command : {"solve " + file, "sweep " + file, "plot " + file, "animate " + file,
                                           "run " + file, "run - < " + file}) {
            INFO(command);
            const Run run = box.run(command + " --out out");
            CHECK(run.exit_code == 2);
            const std::string source = command.find(" - ") != std::string::npos ? "standard input" : file;
            CHECK_THAT(run.err, StartsWith("equibal: error: " + source + ":1: nested more than 64 levels deep"));
            CHECK(count_lines(run.err) == 1);
            CHECK(run.out.empty());
            CHECK(listing(box.path("out")) == before);
        }
    }
    // At the limit toml++ parses it, and what is refused is the first unknown key.
    write_text(box.path("limit.toml"), "[" + repeated("a", 64, ".") + "]\n");
    const Run limit = box.run("solve limit.toml --out out");
    CHECK(limit.exit_code == 2);
    CHECK_THAT(limit.err, StartsWith("equibal: error: limit.toml:1: a: unknown key"));
    CHECK(listing(box.path("out")) == before);
}

TEST_CASE("an output folder at a dangling symlink is refused before the work, and nothing is made where it points",
          "[cli][limits]") {
    const Box box;
    fs::create_symlink("nowhere", box.path("dangling"));
    for (const std::string command : {"solve", "run", "animate", "sweep", "plot"}) {
        INFO(command);
        const Run run = box.run(command + " --out dangling");
        check_refused_up_front(run, "a symlink to nowhere, which does not exist");
        CHECK(run.out.empty());  // no "balancing ..." line: the work never began
    }
    // A dangling symlink on the way to the folder the run would make, too.
    check_refused_up_front(box.run("solve --out dangling/deeper"), "dangling is a symlink to nowhere");
    CHECK_FALSE(fs::exists(box.path("nowhere")));
    CHECK(fs::is_symlink(box.path("dangling")));
}

TEST_CASE("a file the run cannot replace is refused before the work, earlier results untouched", "[cli][limits]") {
    const Box box;
    earlier_results(box, "old");
    fs::create_directories(box.path("old/frames"));
    write_text(box.path("old/frames/frame_0100.png"), "a stale frame of a longer animation");
    // chattr +i: even root cannot replace it (link(2) and rename(2) give EPERM).
    if (std::system(fmt::format("chattr +i '{}' 2>/dev/null", box.path("old/results.json").string()).c_str()) != 0) {
        WARN("chattr +i is not available here: the immutable results.json case is skipped");
        return;
    }
    const auto before = listing(box.path("old"));
    for (const std::string command : {"solve", "run"}) {
        INFO(command);
        const Run run = box.run(command + " --out old");
        check_refused_up_front(run, "cannot replace old/results.json: it is immutable (chattr +i");
        CHECK(run.out.empty());
        CHECK(listing(box.path("old")) == before);
    }
    // A stale frame that the commit would remove, likewise.
    std::system(fmt::format("chattr -i '{}'", box.path("old/results.json").string()).c_str());
    REQUIRE(std::system(fmt::format("chattr +i '{}'", box.path("old/frames/frame_0100.png").string()).c_str()) == 0);
    check_refused_up_front(box.run("animate --frames 4 --out old"), "old/frames/frame_0100.png: it is immutable");
    check_refused_up_front(box.run("run --frames --out old"), "old/frames/frame_0100.png: it is immutable");
    // run without --frames leaves frames/ alone, and so it runs (and replaces results.json).
    const Run fine = box.run("run -q --no-animation --states 19 --nu-steps 3 --out old");
    CHECK(fine.exit_code == 0);
    CHECK_THAT(read_text(box.path("old/results.json")), Contains("\"equibal_version\""));
}

TEST_CASE("a root-owned results.json in an ordinary user's folder is refused before the work", "[cli][limits]") {
    const Box box;
    // The user nobody owns the folder; root owns results.json in it (mode 644: nobody may read it, not write
    // it). fs.protected_hardlinks then forbids nobody to link it, which the commit must do to replace it.
    if (::geteuid() != 0 || std::system("command -v setpriv > /dev/null") != 0) {
        WARN("not root, or no setpriv: the other user's results.json case is skipped");
        return;
    }
    earlier_results(box, "theirs");
    REQUIRE(::chown(box.path("theirs").c_str(), 65534, 65534) == 0);
    const auto before = listing(box.path("theirs"));
    const std::string as_nobody = "setpriv --reuid=65534 --regid=65534 --clear-groups";
    // First that the premise holds: the link the commit makes fails for nobody.
    const Run link = box.shell(as_nobody + " ln theirs/results.json theirs/.x");
    REQUIRE(link.exit_code != 0);
    CHECK_THAT(link.err, Contains("Operation not permitted"));
    for (const std::string command : {"solve", "run"}) {
        INFO(command);
        const Run run = box.run(command + " --out theirs", as_nobody);
        check_refused_up_front(run, "cannot replace theirs/results.json: it belongs to another user (uid 0)");
        CHECK(run.out.empty());
        CHECK(listing(box.path("theirs")) == before);
    }
    // Root (CAP_FOWNER) may replace it: no false refusal.
    CHECK(box.run("solve --out theirs").exit_code == 0);
}

TEST_CASE("run and animate write nothing outside their folder: Mesa's shader cache stays off", "[cli][limits][gl]") {
    const Box box;
    // Issue 21: 19 files (184 kB) under ~/.cache/mesa_shader_cache on a fresh cache.
    for (const char* folder : {"home", "cache", "tmp"}) fs::create_directories(box.path(folder));
    const std::string environment = fmt::format("HOME='{}' XDG_CACHE_HOME='{}' TMPDIR='{}'", box.path("home").string(),
                                                box.path("cache").string(), box.path("tmp").string());
    const Run run = box.run("run -q --out r", environment);
    REQUIRE(run.exit_code == 0);
    const Run animate =
        box.run("animate -q --gl osmesa --frames 4 --resolution 320x180 --gif-width 160 --out a", environment);
    REQUIRE(animate.exit_code == 0);
    // Even where the user asked for the cache: the promise is the folder.
    const Run asked = box.run("animate -q --gl egl --frames 4 --resolution 320x180 --gif-width 160 --out b",
                              environment + " MESA_SHADER_CACHE_DISABLE=false");
    REQUIRE(asked.exit_code == 0);
    for (const char* folder : {"home", "cache", "tmp"}) {
        INFO(folder);
        CHECK(listing(box.path(folder)).empty());
    }
}

TEST_CASE("a planted staging folder thousands of folders deep is left, not followed down the stack",
          "[cli][limits]") {
    const Box box;
    // The recovery removes abandoned staging folders of this program's name; one 3000 folders deep drove its
    // recursion through a 256 kB stack (exit 139; 19,000 levels through 4 MiB).
    const fs::path staging = box.path("deep/.equibal-staging-0123456789abcdef");
    fs::create_directories(staging);
    int at = ::open(staging.c_str(), O_RDONLY | O_DIRECTORY);
    for (int level = 0; level < 3000 && at >= 0; ++level) {
        REQUIRE(::mkdirat(at, "a", 0700) == 0);
        const int next = ::openat(at, "a", O_RDONLY | O_DIRECTORY);
        ::close(at);
        at = next;
    }
    REQUIRE(at >= 0);
    ::close(at);
    const Run run = box.shell("ulimit -s 256 && \"$EQUIBAL\" solve --out deep");
    CHECK(run.exit_code == 0);
    CHECK(fs::exists(box.path("deep/results.json")));
    box.shell("rm -rf deep");  // the Box's remove_all would hold a descriptor for every level
}

TEST_CASE("a flag given a value and an unknown subcommand are one line and exit 2, nothing written",
          "[cli][limits]") {
    const Box box;
    earlier_results(box, "out");
    const auto before = listing(box.path("out"));
    // Issue 21: `run --frames=3` wrote 72 frames; `equibal bogus` said "A subcommand is required".
    check_refused_up_front(box.run("run --frames=3 --out out"), "--frames is a flag and takes no value");
    check_refused_up_front(box.run("bogus --out out"), "unknown subcommand \"bogus\"");
    CHECK(listing(box.path("out")) == before);
}
