// The figures of the paper's case: every file, its physical size per preset, PNG pixels and pHYs, PDF
// fonts and text, SVG ids, identical bytes run after run and thread count after thread count, and curves
// drawn where the solution's values are.
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/numbers.hpp"
#include "render/plot/handles.hpp"
#include "render/plot/text.hpp"

using namespace equibal;
using namespace equibal::render;
namespace fs = std::filesystem;

namespace {

const Solution& paper_solution() {
    static const Solution solution = [] {
        const PreparedProblem prepared = prepare(Problem{});
        return describe(prepared, balance(prepared, prepared.problem.settings.nu));
    }();
    return solution;
}

const Figure& figure_named(const std::vector<Figure>& figures, const std::string& name) {
    for (const Figure& f : figures)
        if (f.name == name) return f;
    FAIL("no figure " << name);
    throw 0;
}

// The page size a PDF declares: its first /MediaBox [0 0 w h].
std::pair<double, double> media_box(const std::string& pdf) {
    static const std::regex box(R"(/MediaBox\s*\[\s*0\s+0\s+([0-9.]+)\s+([0-9.]+)\s*\])");
    std::smatch m;
    REQUIRE(std::regex_search(pdf, m, box));
    return {std::stod(m[1]), std::stod(m[2])};
}

std::uint32_t big_endian(const std::string& bytes, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
}

struct PngInfo {
    std::uint32_t width = 0, height = 0, pixels_per_metre_x = 0, pixels_per_metre_y = 0;
    int unit = -1;
    int srgb_intent = -1;  // the sRGB chunk's rendering intent, -1 without one
};

// Walks the PNG's chunks: IHDR's size and pHYs' resolution.
PngInfo png_info(const std::string& png) {
    REQUIRE(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    PngInfo info;
    std::size_t at = 8;
    while (at + 8 <= png.size()) {
        const std::uint32_t length = big_endian(png, at);
        const std::string type = png.substr(at + 4, 4);
        if (type == "IHDR") info.width = big_endian(png, at + 8), info.height = big_endian(png, at + 12);
        if (type == "pHYs") {
            info.pixels_per_metre_x = big_endian(png, at + 8);
            info.pixels_per_metre_y = big_endian(png, at + 12);
            info.unit = static_cast<unsigned char>(png[at + 16]);
        }
        if (type == "sRGB") info.srgb_intent = static_cast<unsigned char>(png[at + 8]);
        at += 12 + length;
    }
    return info;
}

fs::path temporary_folder(const std::string& what) {
    std::random_device device;
    const fs::path folder = fs::temp_directory_path() / ("equibal-test-" + what + "-" + std::to_string(device()));
    fs::create_directories(folder);
    return folder;
}

void write(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// Runs a shell command; its exit code and standard output.
std::pair<int, std::string> shell(const std::string& command, const fs::path& folder) {
    const fs::path out = folder / "shell-output.txt";
    const int status = std::system((command + " > '" + out.string() + "' 2>&1").c_str());
    std::ifstream in(out);
    std::ostringstream text;
    text << in.rdbuf();
    return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1000, text.str()};
}

const std::vector<std::string> kNames = {"fig3",         "fig3a_torque",        "fig3b_force_x", "fig3c_force_y",
                                         "motor_torque", "shaking_force_polar", "centre_of_mass", "joint_loads",
                                         "coefficients", "mechanism"};

}  // namespace

TEST_CASE("figures: every figure of the issue, at its preset's physical size", "[figures]") {
    const std::vector<Figure> figures = solution_figures(paper_solution());
    std::vector<std::string> names;
    for (const Figure& f : figures) names.push_back(f.name);
    CHECK(names == kNames);
    // The names the output folder is checked against before any solve (issue 21) are these.
    CHECK(std::vector<std::string>(kSolutionFigureNames.begin(), kSolutionFigureNames.end()) == kNames);

    for (const SizePreset& preset : kSizePresets) {
        INFO("preset " << preset.name);
        const std::vector<Figure> sized = solution_figures(paper_solution(), {preset});
        for (const Figure& f : sized) {
            const bool row = f.name == "fig3" || f.name == "joint_loads" || f.name == "coefficients";
            const double expected = (row ? preset.double_column_mm : preset.single_column_mm) * 72.0 / 25.4;
            INFO(f.name);
            CHECK(f.width_pt == Approx(expected).margin(1e-9));
            CHECK(f.height_pt > 0.3 * f.width_pt);
            CHECK(f.height_pt <= 1.0 * f.width_pt + 1e-9);
        }
        // The PDF's page is that size to 0.5 pt.
        const Figure& fig3 = figure_named(sized, "fig3");
        const auto [w, h] = media_box(pdf_bytes(fig3, "equibal test"));
        CHECK(std::abs(w - preset.double_column_mm * 72.0 / 25.4) <= 0.5);
        CHECK(std::abs(h - fig3.height_pt) <= 0.5);
        const Figure& single = figure_named(sized, "fig3a_torque");
        CHECK(std::abs(media_box(pdf_bytes(single, "equibal test")).first - preset.single_column_mm * 72.0 / 25.4) <= 0.5);
    }
    CHECK(find_preset("springer") == &kSizePresets[0]);
    CHECK(find_preset("a4") == nullptr);
}

TEST_CASE("figures: a PNG is width x dpi pixels and says its dpi and that it is sRGB", "[figures][png]") {
    const std::vector<Figure> figures = solution_figures(paper_solution());
    const Figure& fig3 = figure_named(figures, "fig3");
    for (int dpi : {300, 150, 600}) {
        const PngInfo info = png_info(png_bytes(fig3, dpi));
        CHECK(info.width == static_cast<std::uint32_t>(std::lround(174.0 / 25.4 * dpi)));  // 174 mm at dpi
        CHECK(info.height == static_cast<std::uint32_t>(std::lround(fig3.height_pt / 72.0 * dpi)));
        CHECK(info.unit == 1);  // per metre
        CHECK(info.pixels_per_metre_x * 0.0254 == Approx(dpi).margin(0.013));  // whole pixels per metre
        CHECK(info.pixels_per_metre_y == info.pixels_per_metre_x);
        CHECK(info.srgb_intent == 0);  // sRGB, perceptual
    }
}

TEST_CASE("figures: identical bytes run after run and on one or two threads", "[figures][reproducible]") {
    const std::vector<Figure> figures = solution_figures(paper_solution());
    const std::vector<RenderedFile> one = render_all(figures, {}, 300, "equibal test", 1);
    const std::vector<RenderedFile> two = render_all(figures, {}, 300, "equibal test", 2);
    const std::vector<RenderedFile> again = render_all(solution_figures(paper_solution()), {}, 300, "equibal test", 2);
    REQUIRE(one.size() == 3 * kNames.size());
    REQUIRE(two.size() == one.size());
    // file_names() lists them in render_all's order, for every choice of formats.
    for (const Formats formats : {Formats{}, Formats{true, false, false}, Formats{false, true, true}}) {
        std::vector<std::string> rendered;
        for (std::size_t i = 0; i < one.size(); ++i) {
            const std::string extension = one[i].name.substr(one[i].name.rfind('.') + 1);
            if ((extension == "pdf" && formats.pdf) || (extension == "svg" && formats.svg) ||
                (extension == "png" && formats.png))
                rendered.push_back(one[i].name);
        }
        CHECK(file_names(kSolutionFigureNames, formats) == rendered);
    }
    for (std::size_t i = 0; i < one.size(); ++i) {
        INFO(one[i].name);
        CHECK(two[i].name == one[i].name);
        CHECK(two[i].content == one[i].content);
        CHECK(again[i].content == one[i].content);
    }
    // No creation date unless SOURCE_DATE_EPOCH asks for one.
    if (std::getenv("SOURCE_DATE_EPOCH") == nullptr)
        for (const RenderedFile& f : one)
            if (f.name.ends_with(".pdf")) CHECK(f.content.find("/CreationDate") == std::string::npos);
}

TEST_CASE("figures: every SVG is XML and no two figures share an id", "[figures][svg]") {
    const std::vector<Figure> figures = solution_figures(paper_solution());
    const fs::path folder = temporary_folder("svg");
    std::map<std::string, std::string> owner;  // id -> figure
    static const std::regex id(R"(\sid="([^"]+)\")");
    for (const Figure& f : figures) {
        const std::string svg = svg_bytes(f, SvgMode::Inline);
        CHECK(svg.find("<?xml") == std::string::npos);
        write(folder / (f.name + ".svg"), svg_bytes(f, SvgMode::File));
        std::set<std::string> mine;
        for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id); it != std::sregex_iterator(); ++it) {
            const std::string name = (*it)[1];
            CHECK(name.rfind(f.name + "-", 0) == 0);
            CHECK(mine.insert(name).second);  // unique within the figure
            const auto [where, fresh] = owner.emplace(name, f.name);
            if (!fresh && where->second != f.name) FAIL("id " << name << " in both " << where->second << " and " << f.name);
        }
        CHECK(!mine.empty());
        // An accessible name: the figure's title, referenced from the root element.
        CHECK(svg.find("<svg role=\"img\" aria-labelledby=\"" + f.name + "-title\"") == 0);
        CHECK(svg.find("<title id=\"" + f.name + "-title\">" + f.title + "</title>") != std::string::npos);
    }
    const auto [code, output] = shell("xmllint --noout '" + folder.string() + "'/*.svg", folder);
    INFO(output);
    CHECK(code == 0);
    fs::remove_all(folder);
}

TEST_CASE("figures: PDFs embed every font and carry their text", "[figures][pdf]") {
    const std::vector<Figure> figures = solution_figures(paper_solution());
    const fs::path folder = temporary_folder("pdf");
    for (const Figure& f : figures) write(folder / (f.name + ".pdf"), pdf_bytes(f, "equibal test"));
    for (const Figure& f : figures) {
        INFO(f.name);
        const auto [code, fonts] = shell("pdffonts '" + (folder / (f.name + ".pdf")).string() + "'", folder);
        REQUIRE(code == 0);
        std::istringstream lines(fonts);
        std::string line;
        int rows = 0;
        for (int n = 0; std::getline(lines, line); ++n) {
            if (n < 2 || line.empty()) continue;  // the header and its rule
            ++rows;
            INFO(line);
            CHECK(line.find(" yes ") != std::string::npos);  // the "emb" column
            CHECK((line.find("LMRoman") != std::string::npos || line.find("LatinModernMath") != std::string::npos));
        }
        CHECK(rows >= 1);
    }
    const auto [code, text] = shell("pdftotext '" + (folder / "fig3.pdf").string() + "' -", folder);
    REQUIRE(code == 0);
    for (const char* expected : {"Crank angle", "Shaking torque", "Shaking force", "270", "360", "(a)", "(c)", "initial",
                                 "balanced", "peak reduced", "by 65.93", "by 98.70", "by 99.99"})
        CHECK_THAT(text, Catch::Matchers::Contains(expected));
    const auto [info_code, info] = shell("pdfinfo '" + (folder / "fig3.pdf").string() + "'", folder);
    CHECK_THAT(info, Catch::Matchers::Contains("Creator:         equibal test"));
    CHECK_THAT(info, Catch::Matchers::Contains("Title:           Fig. 3"));
    fs::remove_all(folder);
}

// Fig. 3 (a) drawn into a known rectangle: the initial torque's peak and the balanced zero line are
// where the solution's values put them.
TEST_CASE("figures: Fig. 3's curves land where the solution's values are", "[figures][pixels]") {
    const Solution& s = paper_solution();
    const double scale = 4.0;
    const int width = 240 * 4, height = 180 * 4;
    const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
    const CairoPtr cr(cairo_create(surface.get()));
    cairo_scale(cr.get(), scale, scale);
    set_background(cr.get());
    Plot panel = fig3_panel(s, 0);
    panel.notes.clear();
    panel.legend = false;
    const Frame frame = draw_plot(cr.get(), panel, {0, 0, 240, 180}, {}, {40, 10, 5, 30});  // left, right, top, bottom
    cairo_surface_flush(surface.get());
    // The axes are where the margins put them, and the range holds the data.
    CHECK(frame.box.x == Approx(40));
    CHECK(frame.box.right() == Approx(230));
    CHECK(frame.box.y == Approx(5));
    CHECK(frame.box.bottom() == Approx(150));
    CHECK(frame.x0 == 0.0);
    CHECK(frame.x1 == 360.0);

    std::size_t peak = 0;
    for (std::size_t j = 0; j < s.initial.shaking.size(); ++j)
        if (s.initial.shaking[j](0) > s.initial.shaking[peak](0)) peak = j;
    CHECK(s.initial.shaking[peak](0) == Approx(s.summary.torque.initial.peak));
    auto pixel_near = [&](double x_pt, double y_pt, const Colour& c) {
        const unsigned char* data = cairo_image_surface_get_data(surface.get());
        const int stride = cairo_image_surface_get_stride(surface.get());
        const int cx = static_cast<int>(std::lround(x_pt * scale)), cy = static_cast<int>(std::lround(y_pt * scale));
        const int r = static_cast<int>(std::lround(c.r * 255)), g = static_cast<int>(std::lround(c.g * 255)), b = static_cast<int>(std::lround(c.b * 255));
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) {
                const std::uint32_t p = reinterpret_cast<const std::uint32_t*>(data + (cy + dy) * stride)[cx + dx];
                const int pr = (p >> 16) & 0xFF, pg = (p >> 8) & 0xFF, pb = p & 0xFF;
                if (std::abs(pr - r) < 40 && std::abs(pg - g) < 40 && std::abs(pb - b) < 40) return true;
            }
        return false;
    };
    // Independently of the frame's mapping: x from the crank angle over the box, y from the peak's value
    // over the range the frame shows.
    const double x = 40 + s.crank_angle_deg[peak] / 360.0 * 190;
    const double y = 150 - (s.summary.torque.initial.peak - frame.y0) / (frame.y1 - frame.y0) * 145;
    CHECK(pixel_near(x, y, kInitialColour));
    CHECK_FALSE(pixel_near(x, y - 8, kInitialColour));
    const double zero = 150 - (0.0 - frame.y0) / (frame.y1 - frame.y0) * 145;
    CHECK(pixel_near(40 + 45.0 / 360 * 190, zero, kBalancedColour));
    CHECK(frame.y1 >= s.summary.torque.initial.peak);
    CHECK(frame.y0 <= -s.summary.torque.initial.peak);
}

TEST_CASE("numbers: percentages are truncated, never rounded up to 100", "[figures][numbers]") {
    const std::string thin(kThinSpace), minus(kMinus);
    CHECK(unsigned_percent(99.99999999999977) == "99.99" + thin + "%");
    CHECK(unsigned_percent(-65.93412) == "65.93" + thin + "%");
    CHECK(unsigned_percent(100.0) == "100.00" + thin + "%");
    CHECK(unsigned_percent(65.93) == "65.93" + thin + "%");  // 65.929999... in binary
    CHECK(signed_percent(-99.999) == minus + "99.99" + thin + "%");
    CHECK(signed_percent(61.1549) == "+61.15" + thin + "%");
    CHECK(signed_percent(-0.004) == "0.00" + thin + "%");
    CHECK(change_words({Trend::Fall, -65.934}).phrase() == "reduced by 65.93" + thin + "%");
    CHECK(change_words({Trend::Rise, 61.155}).phrase() == "increased by 61.15" + thin + "%");
    CHECK(change_words({Trend::Rise, std::nan("")}).phrase() == "increased from zero");
    CHECK(change_words({Trend::Unchanged, 0.0}).phrase() == "unchanged");
    CHECK(ascii(signed_percent(-15.999)) == "-15.99 %");
}

TEST_CASE("figures: fig3.tex reads the columns curves.csv has", "[figures][tex]") {
    const std::string tex = fig3_tex(paper_solution());
    for (const char* column : {"torque_initial", "torque_balanced", "force_x_initial", "force_x_balanced", "force_y_initial",
                               "force_y_balanced", "crank_angle_deg"})
        CHECK_THAT(tex, Catch::Matchers::Contains(std::string("=") + column));
    std::size_t axes = 0;
    for (std::size_t at = tex.find("\\begin{axis}"); at != std::string::npos; at = tex.find("\\begin{axis}", at + 1)) ++axes;
    CHECK(axes == 3);
    CHECK_THAT(tex, Catch::Matchers::Contains("{peak reduced}"));
    CHECK_THAT(tex, Catch::Matchers::Contains("{by 65.93\\,\\%}"));
    CHECK_THAT(tex, Catch::Matchers::Contains("\\begin{figure*}"));  // the comment's recipe: it is the text width
    // Balanced braces and environments, so that LaTeX does not stop on it.
    int depth = 0;
    for (char c : tex) {
        depth += c == '{' ? 1 : c == '}' ? -1 : 0;
        CHECK(depth >= 0);
    }
    CHECK(depth == 0);
}

TEST_CASE("figures: the Pareto figure of a sweep", "[figures][pareto]") {
    std::vector<ParetoPoint> front;
    for (int i = 0; i <= 4; ++i) front.push_back({0.25 * i, 1.0, 0.1 + 0.1 * i, 0.4 - 0.1 * i, {}, {}, {}, {}, {}});
    const Figure f = pareto_figure(front, front[2]);
    CHECK(f.name == "pareto");
    CHECK(f.width_pt == Approx(84.0 * 72 / 25.4));
    const fs::path folder = temporary_folder("pareto");
    write(folder / "pareto.pdf", pdf_bytes(f, "equibal test"));
    const auto [code, text] = shell("pdftotext '" + (folder / "pareto.pdf").string() + "' -", folder);
    REQUIRE(code == 0);
    CHECK_THAT(text, Catch::Matchers::Contains("RMS"));
    CHECK_THAT(text, Catch::Matchers::Contains("this file"));
    CHECK_THAT(text, Catch::Matchers::Contains("= 0.5)"));
    CHECK_THAT(text, Catch::Matchers::Contains("= 0.75"));
    fs::remove_all(folder);
}
