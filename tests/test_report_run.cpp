// equibal run end to end: every output and both reports, the summary and the progress lines, --quiet,
// bad input, a hostile name through the command line, and a stage made to fail (in-process, through the
// stage hook) leaving the folder exactly as it was.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <regex>
#include <set>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "cli/run.hpp"
#include "render/figures/figures.hpp"
#include "gl_support.hpp"
#include "report_support.hpp"

using namespace equibal;
namespace fs = std::filesystem;
using equibal::test::count;
using equibal::test::read_bytes;
using equibal::test::ScratchFolder;

using equibal::test::paper_run;
using equibal::test::PaperRun;

TEST_CASE("run: the paper's case writes every output, both reports and the animation", "[run][cli]") {
    EQUIBAL_REQUIRE_GL(render::gl::Backend::automatic);  // paper_run() animates
    const PaperRun& run = paper_run();
    INFO(run.result.err);
    REQUIRE(run.result.exit_code == 0);
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(run.out())) names.insert(entry.path().filename().string());
    for (const char* f : {"report.html", "report.pdf", "results.json", "curves.csv", "pareto.csv", "fig3.tex",
                          "animation.mp4", "animation.gif"})
        CHECK(names.count(f) == 1);
    for (const char* figure :
         {"fig3", "fig3a_torque", "fig3b_force_x", "fig3c_force_y", "motor_torque", "shaking_force_polar",
          "centre_of_mass", "joint_loads", "coefficients", "mechanism", "pareto"})
        for (const char* ext : {".pdf", ".svg", ".png"}) CHECK(names.count(std::string(figure) + ext) == 1);
    for (const std::string& n : names) CHECK(n.find(".tmp") == std::string::npos);
    // Exactly the files that the folder was checked for before the work (issue 21).
    const std::vector<std::string> planned = cli::planned_files(cli::RunOptions{});
    CHECK(std::set<std::string>(planned.begin(), planned.end()) == names);

    // The same numbers as `solve` writes: results.json's optimum and curves.csv (no timing in it) agree.
    ScratchFolder other("run-solve");
    REQUIRE(other.equibal("solve --out out").exit_code == 0);
    CHECK(read_bytes(run.out() / "curves.csv") == read_bytes(other.path() / "out" / "curves.csv"));
    // The figures are those `plot` writes (byte-identical: no timestamps).
    REQUIRE(other.equibal("plot --out out").exit_code == 0);
    CHECK(read_bytes(run.out() / "fig3.pdf") == read_bytes(other.path() / "out" / "fig3.pdf"));
    CHECK(read_bytes(run.out() / "mechanism.svg") == read_bytes(other.path() / "out" / "mechanism.svg"));

    // The summary names every stage with its time and where the report is; progress went to stderr as
    // plain lines (stderr is not a terminal here).
    for (const char* stage : {"read", "solve", "sweep", "figures", "animation", "reports", "write", "total"})
        CHECK(std::regex_search(run.result.out, std::regex(std::string("\\n  ") + stage + R"( +[0-9.]+ (ms|s)\b)")));
    CHECK(run.result.out.find("open out/report.html") != std::string::npos);
    CHECK(run.result.out.find("peak shaking torque reduced by 99.99 %, force x reduced by 65.93 %, force y reduced by "
                              "98.70 %") != std::string::npos);
    CHECK(run.result.err.find("equibal: drawing the figures\n") != std::string::npos);
    CHECK(run.result.err.find('\r') == std::string::npos);

    // The report's PDF carries the animation's four key frames, one per row, large enough that the frame's
    // smallest text (its 7 pt ticks and notes, in a frame 720 px tall drawn at 2 px per point: 14 px per em,
    // animation_frame.cpp) prints at 5 pt or more: 7 pt x (image height / 720) x 2 px / (x-ppi / 72).
    if (!test::on_path("pdfimages")) FAIL("pdfimages is not installed: bash .ci/install installs poppler-utils");
    const test::ProgramRun images = run.folder.shell("pdfimages -list out/report.pdf");
    CHECK(count(images.out, "\n") == 2 + 4);
    const std::regex image_row(R"(\n\s*\d+\s+\d+\s+image\s+(\d+)\s+(\d+)\s+\w+\s+\d+\s+\d+\s+\w+\s+\w+\s+\d+\s+\d+\s+(\d+)\s+(\d+))");
    int frames = 0;
    for (auto it = std::sregex_iterator(images.out.begin(), images.out.end(), image_row); it != std::sregex_iterator(); ++it) {
        const double height_px = std::stod((*it)[2]), ppi = std::stod((*it)[3]);
        const double text_pt = 7.0 * (height_px / 720.0) * 2.0 / (ppi / 72.0);
        INFO("key frame " << (*it)[1] << " x " << (*it)[2] << " at " << ppi << " ppi: its 7 pt text prints at " << text_pt << " pt");
        CHECK(text_pt >= 5.0);
        CHECK(ppi >= 150.0);  // still sharp
        ++frames;
    }
    CHECK(frames == 4);
    const test::ProgramRun fonts = run.folder.shell("pdffonts out/report.pdf");
    CHECK(fonts.exit_code == 0);
    CHECK(std::regex_search(fonts.out, std::regex(R"(\n[^\n]*\sno\s+(yes|no)\s+(yes|no)\s+\d+\s+\d+\n)")) == false);
}

TEST_CASE("run: --quiet prints the reports' paths and nothing else", "[run][cli]") {
    ScratchFolder folder("run-quiet");
    const test::ProgramRun r = folder.equibal("run --quiet --no-animation --out q");
    REQUIRE(r.exit_code == 0);
    CHECK(r.out == "q/report.html\nq/report.pdf\n");
    CHECK(r.err.empty());
    CHECK(fs::exists(folder.path() / "q" / "report.pdf"));
    CHECK(!fs::exists(folder.path() / "q" / "animation.mp4"));
}

TEST_CASE("run: bad input is one line, exit code 2, and nothing written", "[run][cli]") {
    ScratchFolder folder("run-bad");
    for (const char* arguments :
         {"run --nu 2 --out o", "run missing.toml --out o", "run --nu-steps 1 --out o", "run --states 2 --out o"}) {
        INFO(arguments);
        const test::ProgramRun r = folder.equibal(arguments);
        CHECK(r.exit_code == 2);
        CHECK(count(r.err, "\n") == 1);
        CHECK(r.err.rfind("equibal: error: ", 0) == 0);
        CHECK(!fs::exists(folder.path() / "o"));
    }
}

TEST_CASE("run: a name with <script>, quotes and & goes through the command line as text", "[run][cli]") {
    ScratchFolder folder("run-name");
    const std::string name = "<script>alert(\"x & 'y'\")<script>";  // a plain file name: no slash
    std::string toml = read_bytes(fs::path(EQUIBAL_SOURCE_DIR) / "examples" / "paper.toml");
    toml = std::regex_replace(toml, std::regex(R"(name = "paper")"), R"(name = "<script>alert(\"x & 'y'\")<script>")");
    REQUIRE(toml.find("name = \"<script>") != std::string::npos);
    test::write_bytes(folder.path() / "hostile.toml", toml);
    const test::ProgramRun r = folder.equibal("run hostile.toml --no-animation --out o");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string html = read_bytes(folder.path() / "o" / "report.html");
    CHECK(html.find("<script") == std::string::npos);
    CHECK(count(html, "&lt;script&gt;alert(&quot;x &amp; &apos;y&apos;&quot;)&lt;script&gt;") >= 2);  // title, heading
    CHECK(html.find("name = &quot;&lt;script&gt;alert(\\&quot;x &amp; &apos;y&apos;\\&quot;)&lt;script&gt;&quot;") !=
          std::string::npos);  // the echo
    if (!test::on_path("pdftotext")) FAIL("pdftotext is not installed: bash .ci/install installs poppler-utils");
    const test::ProgramRun text = folder.shell("pdftotext -raw o/report.pdf -");
    CHECK(text.out.find("Dynamic balancing of " + name) != std::string::npos);
}

TEST_CASE("run: a stage made to fail leaves the folder as it was and no half-written report", "[run]") {
    ScratchFolder folder("run-fail");
    const fs::path out = folder.path() / "out";
    // Earlier outputs, and a file of another command that run does not write.
    {
        cli::RunOptions first;
        first.out = out.string();
        first.animation = false;
        cli::Progress quiet(cli::Progress::Mode::Quiet, {});
        cli::run(first, quiet);
    }
    {
        cli::RunOptions first;
        first.animation = false;
        std::set<std::string> written;
        for (const auto& [name, bytes] : test::snapshot(out)) written.insert(name);
        const std::vector<std::string> planned = cli::planned_files(first);
        CHECK(std::set<std::string>(planned.begin(), planned.end()) == written);  // without the animation's
    }
    test::write_bytes(out / "notes.txt", "mine");
    const auto before = test::snapshot(out);
    REQUIRE(before.count("report.html") == 1);
    REQUIRE(before.count("report.pdf") == 1);

    for (std::string_view stage : cli::kStages) {
        // The animation runs beside the other stages: with it on, a failure elsewhere must also wait for it.
        for (bool animation : {false, true}) {
            if (stage == "animation" && !animation) continue;
            if (animation && stage != "animation" && stage != "figures" && stage != "reports") continue;
            {
                INFO("failing stage: " << stage << (animation ? " (with the animation)" : ""));
                cli::RunOptions options;
                options.out = out.string();
                options.nu = 0.3;  // other results than the earlier run's: a partial write would show
                options.animation = animation;
                cli::Progress quiet(cli::Progress::Mode::Quiet, {});
                const std::string failing(stage);
                auto hook = [&](std::string_view s) {
                    if (s == failing) throw std::runtime_error("injected failure in " + failing);
                };
                CHECK_THROWS_WITH(cli::run(options, quiet, hook), "injected failure in " + failing);
                CHECK(test::snapshot(out) == before);
            }
        }
    }
    // Into a folder that did not exist: a failure leaves no folder.
    cli::RunOptions options;
    options.out = (folder.path() / "new" / "out").string();
    options.animation = false;
    cli::Progress quiet(cli::Progress::Mode::Quiet, {});
    CHECK_THROWS(cli::run(options, quiet, [](std::string_view s) {
        if (s == "reports") throw std::runtime_error("injected");
    }));
    CHECK(!fs::exists(folder.path() / "new"));
}

TEST_CASE("run: a four-bar writes both reports, the figures and the animation, and no word of a slider",
          "[run][cli][four-bar]") {
    EQUIBAL_REQUIRE_GL(render::gl::Backend::automatic);
    test::ScratchFolder folder("run-four-bar");
    const test::ProgramRun run = folder.equibal("run " + std::string(EQUIBAL_SOURCE_DIR) + "/examples/four_bar.toml --out out");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const fs::path out = folder.path() / "out";
    for (const char* name : {"report.html", "report.pdf", "results.json", "animation.mp4", "animation.gif", "fig3.pdf",
                             "fig3.tex", "joint_loads.pdf", "mechanism.svg", "pareto.csv"})
        CHECK(fs::exists(out / name));
    // The reports' words: the four-bar's own, nothing of the slider-crank's slide or slider.
    const std::string raw = test::read_bytes(out / "report.html");
    // Its text: the inlined SVGs (glyph outlines), the style sheet and the tags left out (by hand: std::regex
    // recurses per character and would overflow the stack on 4 MB).
    std::string html;
    for (std::size_t at = 0; at < raw.size();) {
        std::size_t skip_to = std::string::npos;
        for (const auto& [open, close] : {std::pair{"<svg", "</svg>"}, std::pair{"<style", "</style>"}})
            if (raw.compare(at, std::strlen(open), open) == 0) skip_to = raw.find(close, at) + std::strlen(close);
        if (skip_to == std::string::npos && raw[at] == '<') skip_to = raw.find('>', at) + 1;
        if (skip_to != std::string::npos) {
            html += ' ';
            at = skip_to;
        } else {
            html += raw[at++];
        }
    }
    std::transform(html.begin(), html.end(), html.begin(), [](unsigned char c) { return std::tolower(c); });
    CHECK(html.find("slid") == std::string::npos);
    CHECK(html.find("rocker") != std::string::npos);
    CHECK(html.find("four-bar") != std::string::npos);
    if (!test::on_path("pdftotext")) FAIL("pdftotext is not installed: bash .ci/install installs poppler-utils");
    std::string pdf = folder.shell("(pdftotext out/report.pdf - && pdfinfo out/report.pdf)").out;
    std::transform(pdf.begin(), pdf.end(), pdf.begin(), [](unsigned char c) { return std::tolower(c); });
    CHECK(pdf.find("slid") == std::string::npos);
    CHECK(pdf.find("balancing of a four-bar mechanism") != std::string::npos);  // the metadata's subject
    CHECK(pdf.find("rocker") != std::string::npos);
    // Table 2 with nine variables: the rocker's r3, xC3 and yC3 set as formulas.
    CHECK(raw.find("<msub><mi>r</mi><mn>3</mn></msub>") != std::string::npos);
    CHECK(test::count(raw, "<msub><mi>C</mi><mn>3</mn></msub>") >= 2);
}
