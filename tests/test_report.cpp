// The reports' content and writers, in-process: escaping, formulas, number formats, what the paper's
// case's report says, report.html against its approval file, the templates' use of braces, the embedded
// fonts against the installed files, and report.pdf read back with poppler's tools.
#include <cmath>
#include <numbers>
#include <regex>
#include <set>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <pango/pango.h>

#include "io/results.hpp"
#include "render/figures/figures.hpp"
#include "render/report/report.hpp"
#include "render/report/report_html.hpp"
#include "render/report/report_pdf.hpp"
#include "approval.hpp"
#include "render/plot/text.hpp"
#include "report_support.hpp"

using namespace equibal;
namespace fs = std::filesystem;
using namespace equibal::render;
using equibal::test::count;
using equibal::test::paper_case;
using equibal::test::plain_of_markup;
using equibal::test::read_bytes;
using equibal::test::ScratchFolder;

namespace {

const std::string kHostileName = "<script>alert(\"x & 'y'\")</script>";  // no slash: "</script" has one
const std::string kHostileNameNoSlash = "<script>alert(\"x & 'y'\")<script>";

ReportInputs paper_inputs(bool animation) {
    const test::PaperCase& c = paper_case();
    ReportInputs in;
    in.solution = &c.solution;
    in.front = &c.front;
    in.input_label = "the paper's case (embedded)";
    in.input_text = "name = \"paper\"\n[mechanism]\ncrank_length = 0.25\n";
    in.paper_case = true;
    in.version = EQUIBAL_VERSION;
    if (animation) in.animation = AnimationInfo{72, 24.0, 1280, 720};
    return in;
}

// Small stand-ins for the figures' SVG and the fonts, so that the approval file holds the page itself.
HtmlAssets placeholder_assets(const Report& report, const AnimationMedia* media) {
    HtmlAssets assets;
    for (const std::string& name : report_figure_names(report))
        assets.figures[name] = {"<svg id=\"" + name + "-placeholder\" viewBox=\"0 0 10 10\"></svg>",
                                name == "fig3" || name == "coefficients" || name == "joint_loads" ? 493.2 : 238.1};
    assets.font_css = "/* @font-face rules */";
    assets.animation = media;
    return assets;
}

// Times and the version change from run to run: replaced by fixed words.
std::string normalised(std::string html) {
    html = std::regex_replace(html, std::regex(std::string(R"(<span class="num">[0-9.]+)") + "\u2009" + "ms</span>"),
                              "<span class=\"num\">TIME</span>");
    html = std::regex_replace(html, std::regex(std::string("equibal ") + EQUIBAL_VERSION), "equibal VERSION");
    // The optimiser's last gradient is rounding, whose digits change with any change of the solver.
    html = std::regex_replace(html, std::regex(R"(Projected gradient norm</td><td class="l">.*?</td>)"),
                              "Projected gradient norm</td><td class=\"l\">ROUNDING</td>");
    return html;
}

void require_poppler() {
    for (const char* tool : {"pdfinfo", "pdffonts", "pdftotext", "pdftohtml", "pdfimages"})
        if (!test::on_path(tool))
            FAIL(std::string(tool) + " is not installed: bash .ci/install installs it (Debian package poppler-utils)");
}

std::vector<KeyFrame> synthetic_key_frames() {
    std::vector<KeyFrame> frames;
    for (int k = 0; k < 4; ++k) {
        KeyFrame f;
        f.width = 320;
        f.height = 180;
        f.crank_angle_deg = 90.0 * k;
        f.argb.assign(static_cast<std::size_t>(f.width * f.height),
                      0xFF000000u | (static_cast<std::uint32_t>(60 * k) << 16) | 0x8080u);
        frames.push_back(std::move(f));
    }
    return frames;
}

}  // namespace

TEST_CASE("report text: escaped for HTML and for Pango markup, the shorthands kept as text", "[report]") {
    CHECK(escape_html("<a href='x'>&\"") == "&lt;a href=&#39;x&#39;&gt;&amp;&quot;");
    for (const std::string& s : {kHostileName, std::string("a_{b}^{c} {d}"), std::string("plain")}) {
        const std::string escaped = escape_pango(s);
        CHECK(plain_of_markup(escaped) == s);                       // Pango reads back exactly the text
        CHECK(plain_of_markup(expand_markup(escaped, 10.0)) == s);  // "_{" stays text, no subscript
        CHECK(expand_markup(escaped, 10.0).find("<span") == std::string::npos);
    }
    Rich r;
    r.text(kHostileName).math(Math::sym("Pi", "4"));
    CHECK(r.html().find("<script") == std::string::npos);
    CHECK(r.html().find("&lt;script&gt;alert(&quot;x &amp; &#39;y&#39;&quot;)") != std::string::npos);
    CHECK(plain_of_markup(expand_markup(r.pango(), 10.0)) == kHostileName + "\u03A04");
}

TEST_CASE("report text: a joint's name with an underscore as the point with the rest as subscript", "[report]") {
    using M = Math;
    // A slide P_ram and a compound hinge B_coupler: the base, its subscript; a plain name stays mi(name).
    CHECK(M::named("P_ram").mathml() == M::sub(M::mi("P"), M::mi("ram")).mathml());
    CHECK(M::named("P_ram").mathml().find('_') == std::string::npos);
    CHECK(M::named("B_coupler").pango() == "<i>B</i>_{coupler}");
    CHECK(M::named("O").mathml() == M::mi("O").mathml());
    CHECK(M::named("G1").pango() == M::mi("G1").pango());
}

TEST_CASE("report text: formulas as MathML and as a line of Pango markup", "[report]") {
    using M = Math;
    CHECK(M::frac(M::mi("x"), M::mn("2")).mathml() == "<mfrac><mi>x</mi><mn>2</mn></mfrac>");
    CHECK(M::mi("nu").mathml() == "<mi>\u03BD</mi>");                         // MathML italicises it
    CHECK(M::mi("Pi").mathml() == "<mi mathvariant=\"normal\">\u03A0</mi>");  // a capital stays upright
    CHECK(M::bold("z").mathml() == "<mi>\U0001D433</mi>");                    // mathematical bold z
    CHECK(M::mn("-0.25").mathml() == "<mn>\u22120.25</mn>");
    // Fences around plain content do not stretch (the font's size variant is wider); around a fraction they do.
    CHECK(M::row({M::mi("f"), M::mo("("), M::bold("z"), M::mo(")")}).mathml() ==
          "<mrow><mi>f</mi><mrow><mo stretchy=\"false\">(</mo><mi>\U0001D433</mi><mo "
          "stretchy=\"false\">)</mo></mrow></mrow>");
    CHECK(M::row({M::mo("("), M::frac(M::mi("a"), M::mi("b")), M::mo(")")}).mathml() ==
          "<mrow><mrow><mo>(</mo><mfrac><mi>a</mi><mi>b</mi></mfrac><mo>)</mo></mrow></mrow>");
    // A minus after a relation is a prefix operator: grouped with its operand.
    CHECK(M::row({M::mi("a"), M::mo("="), M::mo("-"), M::mi("b")}).mathml() ==
          "<mrow><mi>a</mi><mo>=</mo><mrow><mo>\u2212</mo><mi>b</mi></mrow></mrow>");
    // The linear form: subscripts as the text layer's shorthand, Greek as math italic, no break at "=".
    CHECK(M::sym("Pi", "4").pango() == "\u03A0_{4}");
    CHECK(M::row({M::mi("nu"), M::mo("="), M::mn("0.5")}).pango() == "\U0001D708\u00A0=\u00A00.5");
    CHECK(M::sub(M::mi("x"), M::sub(M::mi("C"), M::mn("2"))).pango() == "<i>x</i>_{<i>C</i>2}");
    CHECK(math_letter("omega") == "\U0001D714");
}

TEST_CASE("report numbers: a real minus, no -0, exponents as powers of ten, signed changes", "[report]") {
    CHECK(fixed(-1e-17, 15) == "0.000000000000000");
    CHECK(fixed(-0.25, 2) == "\u22120.25");
    CHECK(fixed(0.134781419301914, 15) == "0.134781419301914");
    CHECK(significant(2829.66).html() == "<span class=\"num\">2829.66</span>");
    CHECK(significant(12540.3, 4).html() == "<span class=\"num\">12540</span>");  // never 1.254e+04
    const Rich tiny = significant(3.12639e-13);
    CHECK(tiny.html().find("<mn>3.1</mn>") != std::string::npos);
    CHECK(tiny.html().find("<msup><mn>10</mn><mn>\u221213</mn></msup>") != std::string::npos);
    CHECK(significant(9.9999e-8, 6).html().find("<mn>\u22127</mn>") != std::string::npos);  // 10 x 10^-8 carried
    CHECK(signed_percent(12.345) == "+12.34\u2009%");  // truncated, as every percentage
    CHECK(signed_percent(-7.761) == "\u22127.76\u2009%");
    CHECK(signed_percent(0.001) == "0.00\u2009%");
}

TEST_CASE("report content: what the paper's case's report says follows from its numbers", "[report]") {
    const test::PaperCase& c = paper_case();
    const Report r = build_report(paper_inputs(true));
    // Table 2: six variables; r1 has no effect (the crank turns at constant speed) and is marked.
    REQUIRE(r.design_table.rows.size() == c.solution.design.size());
    for (std::size_t i = 0; i < c.solution.design.size(); ++i) {
        CHECK(r.design_table.rows[i].emphasis == c.solution.design[i].no_effect);
        // Nine significant digits, or "≈ 0" within 1e-9 of the variable's range from zero (rounding).
        const DesignVariable& v = c.solution.design[i];
        const double z = c.solution.balanced.z[i];
        const bool rounding = z != 0.0 && std::abs(z) <= 1e-9 * (v.upper - v.lower);
        CHECK(r.design_table.rows[i].cells[4].pango().find(rounding ? std::string("\u2248") : significant(z, kDesignDigits).pango()) !=
              std::string::npos);
    }
    REQUIRE(c.solution.design[0].no_effect);
    bool reason = false;
    for (const Rich& note : r.design_table.notes)
        reason = reason || plain_of_markup(note.pango()).find("constant speed") != std::string::npos;
    CHECK(reason);
    // Table 3 carries the paper's reductions beside ours.
    CHECK(r.shaking_table.header.size() == 8);
    CHECK(r.shaking_table.rows[0].cells[4].pango().find("99.99") != std::string::npos);
    CHECK(r.shaking_table.rows[2].cells[4].pango().find("98.7") != std::string::npos);
    CHECK(r.shaking_table.rows[1].cells[3].pango().find(signed_percent(c.solution.summary.force_x.peak_change.percent)) !=
          std::string::npos);
    // The front: nu from 0.1 to 0.9 give the same optimum, so the text says the choice does not matter there.
    std::string pareto;
    for (const Block& b : r.pareto.text) pareto += plain_of_markup(b.paragraph.pango());
    CHECK(pareto.find("does not matter") != std::string::npos);
    CHECK(pareto.find("0.1") != std::string::npos);
    CHECK(pareto.find("0.9") != std::string::npos);
    CHECK(r.pareto_table.rows.size() == c.front.size());
    int marked = 0;
    for (const Table::Row& row : r.pareto_table.rows) marked += row.emphasis ? 1 : 0;
    CHECK(marked == 1);
    // Joint loads: in the paper's case every peak falls and the RMS load at B rises; the text says both.
    std::string loads;
    for (const Block& b : r.loads.text) loads += plain_of_markup(b.paragraph.pango());
    CHECK(loads.find("No joint's peak load rises") != std::string::npos);
    CHECK(loads.find("RMS load") != std::string::npos);
    const int B = c.solution.joint_index("B");
    CHECK(c.solution.balanced.joint_loads[static_cast<std::size_t>(B)].force_magnitude.size() ==
          c.solution.crank_angle_deg.size());
    // Eight sections, each with a title; the figures the writers need.
    CHECK(r.sections().size() == 8);
    const std::vector<std::string> names = report_figure_names(r);
    CHECK(std::set<std::string>(names.begin(), names.end()) ==
          std::set<std::string>{"mechanism", "fig3", "shaking_force_polar", "centre_of_mass", "coefficients", "pareto",
                                "joint_loads", "motor_torque"});
}

TEST_CASE("report.html: the paper's case against its approval file (times and version normalised)",
          "[report][approval]") {
    const Report r = build_report(paper_inputs(true));
    const AnimationMedia media{"MP4 bytes", "PNG bytes"};
    const std::string html = normalised(report_html(r, placeholder_assets(r, &media)));
    const test::Approval approval =
        test::check_approval(html, fs::path(EQUIBAL_SOURCE_DIR) / "tests" / "approval" / "report.html");
    if (!approval.approved) FAIL(approval.message());
    CHECK_FALSE(fs::exists(approval.received_file));
}

TEST_CASE("report.html: every section, table, figure, caption and cell is filled", "[report]") {
    const Report r = build_report(paper_inputs(true));
    const AnimationMedia media{"MP4", "PNG"};
    const std::string html = report_html(r, placeholder_assets(r, &media));
    CHECK(html.find("{{") == std::string::npos);
    for (const Section* s : r.sections()) {
        CHECK(count(html, "<section id=\"" + s->id + "\">") == 1);
        CHECK(count(html, "<a href=\"#" + s->id + "\">") == 1);
    }
    for (const std::string& name : report_figure_names(r)) CHECK(count(html, "id=\"fig-" + name + "\"") == 1);
    for (const char* id : {"table-1", "table-2", "table-3", "table-4", "table-5", "table-6"})
        CHECK(count(html, std::string("id=\"") + id + "\"") == 1);
    CHECK(html.find("<td class=\"l\"></td>") == std::string::npos);
    CHECK(html.find("<td class=\"r\"></td>") == std::string::npos);
    CHECK(html.find("<figcaption></figcaption>") == std::string::npos);
    CHECK(html.find("<p></p>") == std::string::npos);
    CHECK(count(html, "<math display=\"block\">") >= 9);  // Eq. 1, 2, 4, 5, 6, 7, 8 and more
    CHECK(count(html, "<span class=\"eqno\">(8)</span>") == 1);
    CHECK(html.find("src=\"data:video/mp4;base64," + base64("MP4") + "\"") != std::string::npos);
    CHECK(html.find("poster=\"data:image/png;base64," + base64("PNG") + "\"") != std::string::npos);
    // Without an animation the page says so and has no <video>.
    const Report none = build_report(paper_inputs(false));
    const std::string without = report_html(none, placeholder_assets(none, nullptr));
    CHECK(without.find("<video") == std::string::npos);
    CHECK(without.find("No animation was made") != std::string::npos);
}

TEST_CASE("report.html: the templates put user text in double braces only", "[report]") {
    // {{{ }}} is for markup the program escaped itself: these keys and nothing else.
    const std::regex triple(R"(\{\{\{\s*([A-Za-z0-9_.]+)\s*\}\}\})");
    int files = 0;
    for (const char* file : {"report.html.mustache", "table.mustache", "blocks.mustache", "figure.mustache"}) {
        const std::string text = read_bytes(fs::path(EQUIBAL_SOURCE_DIR) / "templates" / file);
        REQUIRE(!text.empty());
        ++files;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), triple); it != std::sregex_iterator(); ++it)
            CHECK_THAT((*it)[1].str(), Catch::Matches(R"(css|font_css|svg|mathml|[a-z0-9_]+_html|[a-z0-9_]+_uri)"));
        for (const char* user : {"name", "input_text", "input_label"}) {
            CHECK(text.find(std::string("{{{") + user) == std::string::npos);
            CHECK(text.find(std::string("{{&") + user) == std::string::npos);
        }
    }
    CHECK(files == 4);
    CHECK(report_template().find("{{name}}") != std::string::npos);
    CHECK(report_template().find("{{input_text}}") != std::string::npos);
}

TEST_CASE("report.html and report.pdf: a name with <script>, quotes and & is text, never markup", "[report]") {
    require_poppler();
    Solution s = paper_case().solution;
    s.name = kHostileName;
    ReportInputs in = paper_inputs(false);
    in.solution = &s;
    in.input_text = "name = \"" + kHostileName + "\"\n</code></pre><script>alert(2)</script>\n";
    const Report r = build_report(in);
    const std::string html = report_html(r, placeholder_assets(r, nullptr));
    CHECK(html.find("<script") == std::string::npos);  // the page has no script at all
    const std::string escaped = "&lt;script&gt;alert(&quot;x &amp; &apos;y&apos;&quot;)&lt;/script&gt;";
    CHECK(count(html, escaped) >= 3);  // the title, the heading, the echoed file
    CHECK(html.find("&lt;/code&gt;&lt;/pre&gt;&lt;script&gt;alert(2)") != std::string::npos);

    const std::vector<Figure> figures = [&] {
        std::vector<Figure> f = solution_figures(s);
        f.push_back(pareto_figure(paper_case().front, trade_off_point(s)));
        return f;
    }();
    const std::string pdf = report_pdf(r, figures, "equibal test");
    ScratchFolder folder("report-escape");
    test::write_bytes(folder.path() / "r.pdf", pdf);
    const test::ProgramRun text = folder.shell("pdftotext -raw r.pdf -");
    REQUIRE(text.exit_code == 0);
    CHECK(text.out.find("Dynamic balancing of " + kHostileName) != std::string::npos);
    CHECK(text.out.find("</code></pre><script>alert(2)</script>") != std::string::npos);
    const test::ProgramRun info = folder.shell("pdfinfo r.pdf");
    CHECK(info.out.find("Title:           Dynamic balancing of " + kHostileName) != std::string::npos);
}

TEST_CASE("report.html: Latin Modern embedded from the installed files, four faces", "[report]") {
    const std::string css = latin_modern_font_faces();
    CHECK(count(css, "@font-face") == 4);
    CHECK(css.find("font-style: italic") != std::string::npos);
    CHECK(css.find("font-weight: 700") != std::string::npos);
    CHECK(css.find("font-family: \"Latin Modern Math\"") != std::string::npos);
    // Independently of fontconfig's library: the files fc-match names, base64-encoded, are the ones in the page.
    ScratchFolder folder("report-fonts");
    for (const char* pattern : {"Latin Modern Roman:style=Regular", "Latin Modern Roman:style=Italic",
                                "Latin Modern Roman:style=Bold", "Latin Modern Math"}) {
        const test::ProgramRun match = folder.shell(std::string("fc-match -f '%{file}' '") + pattern + "'");
        REQUIRE(match.exit_code == 0);
        INFO(pattern << " -> " << match.out);
        REQUIRE(fs::path(match.out).extension() == ".otf");
        CHECK(css.find("base64," + base64(read_bytes(match.out)) + ")") != std::string::npos);
    }
    CHECK(css.size() < 2'000'000);  // four faces, not the whole family
}

TEST_CASE("report.pdf: A4 pages, every font embedded, Table 2 and the reductions as text, an outline", "[report]") {
    require_poppler();
    const test::PaperCase& c = paper_case();
    const Report r = build_report(paper_inputs(true));
    std::vector<Figure> figures = solution_figures(c.solution);
    figures.push_back(pareto_figure(c.front, trade_off_point(c.solution)));
    int asked = 0;
    const std::string pdf = report_pdf(r, figures, "equibal test", [&] {
        ++asked;
        return synthetic_key_frames();
    });
    CHECK(asked == 1);
    ScratchFolder folder("report-pdf");
    test::write_bytes(folder.path() / "r.pdf", pdf);

    const test::ProgramRun info = folder.shell("pdfinfo r.pdf");
    REQUIRE(info.exit_code == 0);
    std::smatch m;
    REQUIRE(std::regex_search(info.out, m, std::regex(R"(Pages:\s+(\d+))")));
    CHECK(std::stoi(m[1]) >= 3);
    CHECK(info.out.find("Page size:       595.276 x 841.89 pts (A4)") != std::string::npos);
    CHECK(info.out.find("Title:           Dynamic balancing of paper") != std::string::npos);
    CHECK(info.out.find("Creator:         equibal test") != std::string::npos);
    CHECK(info.out.find("Keywords:") != std::string::npos);

    const test::ProgramRun fonts = folder.shell("pdffonts r.pdf");
    REQUIRE(fonts.exit_code == 0);
    std::istringstream lines(fonts.out);
    std::string line;
    int listed = 0;
    for (int k = 0; std::getline(lines, line); ++k) {
        if (k < 2 || line.empty()) continue;  // the header and its rule
        ++listed;
        INFO(line);
        CHECK(std::regex_search(line, std::regex(R"(\s(yes|no)\s+(yes|no)\s+(yes|no)\s+\d+\s+\d+$)")));
        CHECK(std::regex_search(line, std::regex(R"(\syes\s+(yes|no)\s+(yes|no)\s+\d+\s+\d+$)")));  // emb = yes
        CHECK(line.find("Type 3") == std::string::npos);
    }
    CHECK(listed >= 3);
    CHECK(fonts.out.find("LMRoman10-Regular") != std::string::npos);

    const test::ProgramRun text = folder.shell("pdftotext -layout r.pdf -");
    REQUIRE(text.exit_code == 0);
    for (std::size_t i = 0; i < c.solution.design.size(); ++i)
        if (std::abs(c.solution.balanced.z[i]) > 1e-9)  // not rounding, which prints as "≈ 0"
            CHECK(text.out.find(significant_parts(c.solution.balanced.z[i], kDesignDigits).mantissa) != std::string::npos);
    for (double reduction : {c.solution.summary.torque.peak_change.reduction(),
                             c.solution.summary.force_x.peak_change.reduction(),
                             c.solution.summary.force_y.peak_change.reduction()}) {
        // "99.99 %" with a thin space, which pdftotext may give as a space or leave out
        const std::string number = fixed(std::floor(reduction * 100.0) / 100.0, 2);
        CHECK(std::regex_search(
            text.out, std::regex(std::regex_replace(number, std::regex(R"(\.)"), R"(\.)") + R"((\s|\xE2\x80\x89)?%)")));
    }
    CHECK(text.out.find("0.590216199") != std::string::npos);  // the paper's column, to Table 2's digits

    const test::ProgramRun outline = folder.shell("pdftohtml -xml -stdout -i -q r.pdf");
    REQUIRE(outline.exit_code == 0);
    CHECK(outline.out.find("<outline>") != std::string::npos);
    int number = 0;
    for (const Section* s : r.sections())
        CHECK(outline.out.find(">" + std::to_string(++number) + " " + s->title + "</item>") != std::string::npos);
    CHECK(outline.out.find("5 Figures</item>") != std::string::npos);
    CHECK(outline.out.find("Key frames of the animation</item>") != std::string::npos);

    const test::ProgramRun images = folder.shell("pdfimages -list r.pdf");
    CHECK(count(images.out, "\n") == 2 + 4);  // a header of two lines, the four key frames: no figure rasterised
}

namespace {

// The four-bar example, solved once, with its front and the file's text; and its tables' numbers read back.
struct FourBarCase {
    std::string text;
    Solution solution;
    std::vector<ParetoPoint> front;
};
const FourBarCase& four_bar_case() {
    static const FourBarCase c = [] {
        FourBarCase f;
        const fs::path path = fs::path(EQUIBAL_SOURCE_DIR) / "examples" / "four_bar.toml";
        f.text = read_bytes(path);
        const Problem problem = io::read_problem(path);
        const PreparedProblem prepared = prepare(problem);
        f.solution = describe(prepared, balance(prepared, problem.settings.nu));
        f.front = pareto_front(prepared, 11);
        return f;
    }();
    return c;
}

ReportInputs four_bar_inputs() {
    const FourBarCase& c = four_bar_case();
    ReportInputs in;
    in.solution = &c.solution;
    in.front = &c.front;
    in.input_label = "examples/four_bar.toml";
    in.input_text = c.text;
    in.paper_case = false;
    in.version = EQUIBAL_VERSION;
    in.animation = AnimationInfo{72, 24.0, 1280, 720};
    return in;
}

// The numbers of a cell's text ("(0.3, 0)", "−0.080000000000000", "31.41592654"), the real minus read as one.
std::vector<double> numbers_in(const Rich& cell) {
    std::string text = plain_of_markup(cell.pango());
    for (std::size_t at = text.find("\u2212"); at != std::string::npos; at = text.find("\u2212")) text.replace(at, 3, "-");
    std::vector<double> out;
    static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it)
        out.push_back(std::stod(it->str()));
    return out;
}

// A number or a one-line array of numbers of the mechanism file, read from its text here (not by io's
// reader): `key = value` in `[section]`.
std::vector<double> file_numbers(const std::string& text, const std::string& section, const std::string& key) {
    const std::size_t start = text.find("\n[" + section + "]");
    REQUIRE(start != std::string::npos);
    const std::string body = text.substr(start + 1, text.find("\n[", start + 1) - start);
    std::smatch m;
    if (!std::regex_search(body, m, std::regex("\n" + key + R"re( *= *([^#\n]*))re"))) return {};
    std::vector<double> out;
    const std::string value = m[1];
    static const std::regex number(R"re(-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)re");
    for (auto it = std::sregex_iterator(value.begin(), value.end(), number); it != std::sregex_iterator(); ++it)
        out.push_back(std::stod(it->str()));
    return out;
}
double file_number(const std::string& text, const std::string& section, const std::string& key, double fallback = 0.0) {
    const std::vector<double> v = file_numbers(text, section, key);
    return v.empty() ? fallback : v.at(0);
}

}  // namespace

TEST_CASE("four-bar report by value: Table 1 and Table 2 cell by cell from its file", "[report][four-bar]") {
    const FourBarCase& c = four_bar_case();
    const std::string& f = c.text;
    const Report r = build_report(four_bar_inputs());
    // Table 1: the file's inputs, and what follows from them computed here.
    const std::vector<double> O = file_numbers(f, "mechanism", "crank_pivot"), D = file_numbers(f, "mechanism", "rocker_pivot");
    const double rpm = file_number(f, "mechanism", "speed_rpm");
    const double m1 = file_number(f, "mass", "crank"), m2 = file_number(f, "mass", "coupler"), m3 = file_number(f, "mass", "rocker");
    struct Row {
        const char* symbol;  // as its formula reads in plain text
        std::vector<double> values;
        const char* unit;
    };
    const std::vector<Row> expected = {
        {"l_{1}", {file_number(f, "mechanism", "crank_length")}, "m"},
        {"l_{2}", {file_number(f, "mechanism", "coupler_length")}, "m"},
        {"l_{3}", {file_number(f, "mechanism", "rocker_length")}, "m"},
        {"l_{0}", {std::hypot(D[0] - O[0], D[1] - O[1])}, "m"},
        {"O", O, "m"},
        {"D", D, "m"},
        {"n", {rpm}, "rpm"},
        {"\U0001D714", {rpm * 2.0 * std::numbers::pi / 60.0}, "rad/s"},
        {"m_{1}", {m1}, "kg"},
        {"m_{2}", {m2}, "kg"},
        {"m_{3}", {m3}, "kg"},
        {"m", {m1 + m2 + m3}, "kg"},
        {"\U0001D6FE", {file_number(f, "mechanism", "triangle_orientation_deg")}, "deg"},
    };
    REQUIRE(r.parameters.rows.size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
        const std::vector<Rich>& cells = r.parameters.rows[k].cells;
        INFO("Table 1 row " << k << ": " << plain_of_markup(cells.at(0).pango()));
        REQUIRE(cells.size() == 4);
        CHECK(plain_of_markup(cells[0].pango()) == expected[k].symbol);
        const std::vector<double> values = numbers_in(cells[2]);
        REQUIRE(values.size() == expected[k].values.size());
        for (std::size_t i = 0; i < values.size(); ++i) CHECK(values[i] == Approx(expected[k].values[i]).epsilon(1e-9));
        CHECK(plain_of_markup(cells[3].pango()) == expected[k].unit);
    }
    // Table 2: per variable its bounds and z0 from the file, the optimum results.json writes, its unit.
    const std::vector<double> lower = file_numbers(f, "design", "lower"), upper = file_numbers(f, "design", "upper"),
                              initial = file_numbers(f, "design", "initial");
    const nlohmann::json results = nlohmann::json::parse(io::results_json(c.solution));
    const std::vector<double> optimum = results["balanced"]["z"].get<std::vector<double>>();
    const std::vector<std::string> names = results["design_variables"].get<std::vector<std::string>>();
    REQUIRE(names.size() == 9);
    REQUIRE(r.design_table.rows.size() == names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
        const std::vector<Rich>& cells = r.design_table.rows[i].cells;
        INFO("Table 2 row of " << names[i]);
        REQUIRE(cells.size() == 6);
        // r1 as r_1 and xC3 as x_{C_3}: its letters in order.
        const std::string symbol = std::regex_replace(plain_of_markup(cells[0].pango()), std::regex("[_{}]"), "");
        CHECK(symbol == names[i]);
        for (std::size_t col = 1; col <= 4; ++col) REQUIRE(numbers_in(cells[col]).size() == 1);
        CHECK(numbers_in(cells[1])[0] == Approx(lower[i]).margin(1e-15));
        CHECK(numbers_in(cells[2])[0] == Approx(upper[i]).margin(1e-15));
        CHECK(numbers_in(cells[3])[0] == Approx(initial[i]).margin(1e-15));
        CHECK(numbers_in(cells[4])[0] == Approx(optimum[i]).margin(1e-15));
        // An asterisk where, and only where, results.json says the variable has no effect.
        bool no_effect = false;
        for (const auto& n : results["no_effect"]) no_effect = no_effect || n == names[i];
        CHECK((plain_of_markup(cells[4].pango()).find('*') != std::string::npos) == no_effect);
        CHECK(r.design_table.rows[i].emphasis == no_effect);
        CHECK(plain_of_markup(cells[5].pango()) == "[m]");
    }
}

TEST_CASE("report.html: the four-bar's against its approval file (times and version normalised)",
          "[report][approval][four-bar]") {
    const Report r = build_report(four_bar_inputs());
    const AnimationMedia media{"MP4 bytes", "PNG bytes"};
    const std::string html = normalised(report_html(r, placeholder_assets(r, &media)));
    const test::Approval approval =
        test::check_approval(html, fs::path(EQUIBAL_SOURCE_DIR) / "tests" / "approval" / "four_bar_report.html");
    if (!approval.approved) FAIL(approval.message());
    CHECK_FALSE(fs::exists(approval.received_file));
}
