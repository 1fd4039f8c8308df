// A linkage and the same one with every mass times 1e-15, 1e-3 or 1e15 draw the same figures and the same
// animation frames as at 1, but for the numbers they print (issue 21); every number prints readably at any
// magnitude: never "0" for a value that is not zero, never more than 12 digits.
//
// The pictures are compared pixel by pixel outside the boxes where the loads' numbers are set (the axes'
// powers of ten that the plot recorder reports, the frames' texts that FrameRenderer reports), and the
// frames' GL shapes by their geometry.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "gl_support.hpp"
#include "io/mechanism_file.hpp"
#include "render/animation/animation_frame.hpp"
#include "render/animation/animation_scene.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/handles.hpp"
#include "render/plot/numbers.hpp"
#include "render/plot/plot.hpp"
#include "render/report/report.hpp"
#include "render/report/report_html.hpp"

using namespace equibal;
using namespace equibal::render;

namespace {

const std::vector<double> kMassScales = {1e-15, 1e-3, 1.0, 1e15};

// examples/four_bar.toml with every mass times `scale`.
Problem four_bar_with_masses_times(double scale) {
    Problem p = io::read_problem((std::filesystem::path(EQUIBAL_SOURCE_DIR) / "examples" / "four_bar.toml").string());
    FourBar& f = p.mechanism.four_bar();
    f.crank_mass *= scale;
    f.coupler_mass *= scale;
    f.rocker_mass *= scale;
    return p;
}

const Solution& solution_at(double scale) {
    static std::map<double, Solution> solved;
    auto it = solved.find(scale);
    if (it == solved.end()) {
        const Problem problem = four_bar_with_masses_times(scale);
        const PreparedProblem prepared = prepare(problem);
        it = solved.emplace(scale, describe(prepared, balance(prepared, problem.settings.nu))).first;
    }
    return it->second;
}

// An image and the boxes [px] where it sets a number that may change with the unit of mass.
struct Picture {
    int width = 0, height = 0;
    std::vector<std::uint32_t> pixels;
    std::vector<Rect> number_boxes;
    bool masked(int x, int y) const {
        for (const Rect& b : number_boxes)
            if (x >= b.x - 1 && x <= b.right() + 1 && y >= b.y - 1 && y <= b.bottom() + 1) return true;
        return false;
    }
};

// The figure rasterised at `scale` px per pt, its powers of ten as the plot recorder saw them.
Picture raster(const Figure& figure, double scale) {
    PlotRecorder recorder;
    Picture p;
    p.width = static_cast<int>(std::ceil(figure.width_pt * scale));
    p.height = static_cast<int>(std::ceil(figure.height_pt * scale));
    const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, p.width, p.height));
    {
        const CairoPtr cr(cairo_create(surface.get()));
        cairo_scale(cr.get(), scale, scale);
        set_background(cr.get());
        figure.draw(cr.get());
    }
    cairo_surface_flush(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x)
            p.pixels.push_back(reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] & 0xFFFFFFu);
    for (const DrawnPlot& d : recorder.plots())
        for (const Rect& b : d.exponent_boxes) p.number_boxes.push_back({b.x * scale, b.y * scale, b.width * scale, b.height * scale});
    return p;
}

int channel_difference(std::uint32_t a, std::uint32_t b) {
    int most = 0;
    for (int shift : {0, 8, 16}) most = std::max(most, std::abs(static_cast<int>((a >> shift) & 0xFF) - static_cast<int>((b >> shift) & 0xFF)));
    return most;
}

// The pixels of `a` and `b` that differ by more than a rounding step, outside both pictures' number boxes.
int differing_pixels(const Picture& a, const Picture& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    int count = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) + static_cast<std::size_t>(x);
            if (channel_difference(a.pixels[i], b.pixels[i]) > 8 && !a.masked(x, y) && !b.masked(x, y)) ++count;
        }
    return count;
}

// The number of digits of a printed number: its digits before the power of ten.
int digit_count(const std::string& mantissa) {
    int n = 0;
    for (char c : mantissa) n += c >= '0' && c <= '9';
    return n;
}

// The value a formatted number stands for, read back independently of the formatter: the mantissa's
// digits (with a real minus) times ten to the exponent.
double read_back(const SignificantParts& p) {
    std::string m = p.mantissa;
    const std::string minus = "\u2212";
    const bool negative = m.rfind(minus, 0) == 0;
    if (negative) m = m.substr(minus.size());
    return (negative ? -1.0 : 1.0) * std::strtod(m.c_str(), nullptr) * std::pow(10.0, p.exponent);
}

}  // namespace

TEST_CASE("numbers: every magnitude from 1e-20 to 1e25 prints readably and reads back", "[numbers][mass-scale]") {
    for (int decade = -20; decade <= 25; ++decade)
        for (double mantissa : {1.0, 1.5, 2.345678912345, 9.99949, 9.9999996})
            for (double sign : {1.0, -1.0})
                for (int digits : {3, 4, 6, 9}) {
                    const double value = sign * mantissa * std::pow(10.0, decade);
                    const SignificantParts p = significant_parts(value, digits);
                    INFO(value << " to " << digits << " digits: " << p.mantissa << " e" << p.exponent);
                    // Never zero, never more than 12 digits, an exponent beyond plain digits' range only.
                    CHECK(read_back(p) != 0.0);
                    CHECK(digit_count(p.mantissa) <= 12);
                    CHECK(p.mantissa.find('e') == std::string::npos);
                    CHECK(std::abs(p.exponent) <= 26);
                    // The value to the digits printed: half a unit of the last significant digit, at most.
                    const int significant = digit_count(p.mantissa) - (std::abs(read_back(p)) < 1 && p.exponent == 0
                                                                            ? static_cast<int>(p.mantissa.find_first_of("123456789") -
                                                                                               p.mantissa.find_first_of("0123456789"))
                                                                            : 0);
                    CHECK(std::abs(read_back(p) - value) <= 0.5 * std::pow(10.0, 1 - significant) * std::abs(value) * 1.0000001);
                    // The markup and the plain text say the same.
                    const std::string markup = significant_markup(value, digits), text = significant_text(value, digits);
                    if (p.exponent == 0) {
                        CHECK(markup == p.mantissa);
                        CHECK(text == p.mantissa);
                    } else {
                        CHECK(markup == p.mantissa + power_of_ten_markup(p.exponent));
                        CHECK(text.rfind(p.mantissa + "e", 0) == 0);
                    }
                }
    // Carries into the next power, in both forms.
    CHECK(significant_text(999999.7, 6) == "1e6");
    CHECK(significant_text(9.99999e-7, 3) == "1e\u22126");
    CHECK(significant_markup(-2.5e21, 6) == "\u22122.5\u00D710^{21}");
    CHECK(significant_markup(0.2, 3) == "0.2");
}

TEST_CASE("figures: every figure of a linkage is the same at any unit of mass but for the powers of ten",
          "[figures][mass-scale]") {
    const double px_per_pt = 2.0;
    std::vector<Picture> reference;
    for (const Figure& f : solution_figures(solution_at(1.0))) reference.push_back(raster(f, px_per_pt));
    for (double scale : kMassScales) {
        if (scale == 1.0) continue;
        const std::vector<Figure> figures = solution_figures(solution_at(scale));
        REQUIRE(figures.size() == reference.size());
        std::size_t powers_of_ten = 0;
        for (std::size_t k = 0; k < figures.size(); ++k) {
            INFO("masses x " << scale << ", " << figures[k].name);
            const Picture p = raster(figures[k], px_per_pt);
            powers_of_ten += p.number_boxes.size();
            CHECK(differing_pixels(reference[k], p) == 0);
        }
        // The loads' axes do print their own powers of ten (the comparison masks something real).
        CHECK(powers_of_ten >= 6);
    }
}

TEST_CASE("animation scene: its shapes are the same at any unit of mass, the discs sized by the linkage's own masses",
          "[animation][mass-scale]") {
    const AnimationScene reference(solution_at(1.0), 72, 1280, 720);
    for (double scale : kMassScales) {
        INFO("masses x " << scale);
        const AnimationScene scene(solution_at(scale), 72, 1280, 720);
        CHECK(scene.disc_radius(scene.heaviest_point_mass()) == Approx(4.5 * scene.unit()));
        CHECK(scene.force_scale() * scene.largest_force() == Approx(reference.force_scale() * reference.largest_force()));
        auto same = [](const gl::ShapeList& a, const gl::ShapeList& b) {
            REQUIRE(a.size() == b.size());
            for (std::size_t i = 0; i < a.size(); ++i) {
                INFO("shape " << i);
                CHECK(a[i].kind == b[i].kind);
                for (auto [p, q] : {std::pair{a[i].a, b[i].a}, std::pair{a[i].b, b[i].b}, std::pair{a[i].c, b[i].c}}) {
                    CHECK(p.x == Approx(q.x).margin(1e-3));
                    CHECK(p.y == Approx(q.y).margin(1e-3));
                }
                CHECK(a[i].radius == Approx(b[i].radius).margin(1e-4));
                CHECK(a[i].sweep == Approx(b[i].sweep).margin(1e-5));
                CHECK(a[i].outline_width == Approx(b[i].outline_width));
            }
        };
        same(scene.background_shapes(), reference.background_shapes());
        for (int frame : {0, 13, 30, 51}) same(scene.shapes(frame), reference.shapes(frame));
    }
}

TEST_CASE("animation frames: the same pixels at any unit of mass but for the loads' numbers", "[animation][mass-scale]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::automatic);
    FrameSettings settings;
    settings.width = 640, settings.height = 360;
    // One renderer at a time: its GL context is current on this thread until the next one is made.
    auto pictures = [&](double scale) {
        FrameRenderer renderer(solution_at(scale), settings);
        std::vector<Picture> frames;
        for (int frame : {0, 30}) {
            Picture& p = frames.emplace_back();
            p.width = settings.width, p.height = settings.height;
            p.pixels.resize(static_cast<std::size_t>(p.width * p.height));
            renderer.render(frame, p.pixels.data());
            for (std::uint32_t& v : p.pixels) v &= 0xFFFFFFu;
            for (const PixelBox& b : renderer.number_boxes()) p.number_boxes.push_back({b.x, b.y, b.width, b.height});
        }
        return frames;
    };
    const std::vector<Picture> reference = pictures(1.0);
    for (double scale : kMassScales) {
        if (scale == 1.0) continue;
        const std::vector<Picture> frames = pictures(scale);
        for (std::size_t k = 0; k < frames.size(); ++k) {
            INFO("masses x " << scale << ", frame " << (k == 0 ? 0 : 30));
            CHECK(frames[k].number_boxes.size() >= 4);  // the peaks, the force's scale, the frame's two loads
            CHECK(differing_pixels(reference[k], frames[k]) == 0);
        }
    }
}

TEST_CASE("report: no number of more than 12 digits and no zero for a load at any unit of mass", "[report][mass-scale]") {
    for (double scale : {1e-15, 1e15}) {
        INFO("masses x " << scale);
        const Problem problem = four_bar_with_masses_times(scale);
        const std::vector<ParetoPoint> front = pareto_front(prepare(problem), 3);
        ReportInputs inputs;
        inputs.solution = &solution_at(scale);
        inputs.front = &front;
        inputs.input_label = "four_bar.toml";
        inputs.version = "test";
        const Report report = build_report(inputs);
        HtmlAssets assets;
        for (const std::string& name : report_figure_names(report)) assets.figures[name] = {"<svg></svg>", 238.1};
        std::string text = std::regex_replace(report_html(report, assets), std::regex("<style[\\s\\S]*?</style>|<[^>]*>"), " ");
        // Every run of digits (with the point between them) is a number the report prints.
        const std::regex number("[0-9][0-9.]*");
        int numbers = 0;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it, ++numbers) {
            INFO(it->str());
            CHECK(digit_count(it->str()) <= 12);
        }
        CHECK(numbers > 100);
        // A load of the linkage is never printed as a bare zero with its unit.
        CHECK_FALSE(std::regex_search(text, std::regex("[^0-9.]0 (N|N\u2009m)\\b")));
    }
}
