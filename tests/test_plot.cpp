// The plot layer: tick placement for awkward ranges, curves drawn where their values are, clipping to the
// axes, the text layer's markup and font check, and an approval test of a small plot's SVG.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "approval.hpp"
#include "render/figures/figure.hpp"
#include "render/plot/handles.hpp"
#include "render/plot/plot.hpp"
#include "render/plot/style.hpp"
#include "render/plot/text.hpp"

using namespace equibal::render;
namespace fs = std::filesystem;

namespace {

const std::string kMinusSign(kMinus);

// Properties every set of ticks must have: ordered, on multiples of a step of 1, 2, 2.5 or 5 times a power
// of ten, covering the data, a readable number of them, and labels that tell them apart.
void check_ticks(const Ticks& t, double data_lo, double data_hi) {
    INFO("ticks for [" << data_lo << ", " << data_hi << "]: lo " << t.lo << " hi " << t.hi << " step " << t.step);
    REQUIRE(t.values.size() >= 2);
    CHECK(t.values.size() <= 12);
    CHECK(t.lo <= std::min(data_lo, data_hi));
    CHECK(t.hi >= std::max(data_lo, data_hi));
    CHECK(t.lo < t.hi);
    const double mantissa = t.step / std::pow(10.0, std::floor(std::log10(t.step)));
    CHECK((std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 2.5) < 1e-9 ||
           std::abs(mantissa - 5) < 1e-9));
    std::set<std::string> labels;
    for (std::size_t i = 0; i < t.values.size(); ++i) {
        const double k = t.values[i] / t.step;
        CHECK(std::abs(k - std::round(k)) < 1e-6);
        if (i > 0) CHECK(t.values[i] > t.values[i - 1]);
        labels.insert(tick_label(t.values[i], t));
    }
    CHECK(labels.size() == t.values.size());
}

std::vector<std::string> labels_of(const Ticks& t) {
    std::vector<std::string> labels;
    for (double v : t.values) labels.push_back(tick_label(v, t));
    return labels;
}

struct Image {
    SurfacePtr surface;
    int width, height;
    // Cairo's RGB24: 0x00RRGGBB per pixel.
    std::uint32_t at(int x, int y) const {
        const unsigned char* data = cairo_image_surface_get_data(surface.get());
        const int stride = cairo_image_surface_get_stride(surface.get());
        return reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] & 0xFFFFFF;
    }
};

std::uint32_t rgb(const Colour& c) {
    auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(v * 255)); };
    return byte(c.r) << 16 | byte(c.g) << 8 | byte(c.b);
}

// How close a pixel is to a colour (largest channel difference, 0..255).
int distance(std::uint32_t a, std::uint32_t b) {
    int d = 0;
    for (int shift : {0, 8, 16}) d = std::max(d, std::abs(static_cast<int>((a >> shift) & 0xFF) - static_cast<int>((b >> shift) & 0xFF)));
    return d;
}

// Whether any pixel within `radius` of (x, y) has colour `c`.
bool colour_near(const Image& image, int x, int y, const Colour& c, int radius = 1) {
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx)
            if (distance(image.at(x + dx, y + dy), rgb(c)) < 40) return true;
    return false;
}

// A plot on a 300 x 200 pt page whose axes' box is known from the margins alone: left 40, right 10, top 10,
// bottom 30, so the box is x 40..290, y 10..170 (in points).
const Margins kMargins{40, 10, 10, 30};

Plot fixed_plot() {
    Plot plot;
    plot.x = {"<i>x</i> [m]", 0.0, 10.0, true, 2.0, false};
    plot.y = {"<i>y</i> [m]", 0.0, 10.0, true, 2.0, false};
    plot.legend = false;
    return plot;
}

Image render_image(const Plot& plot, double scale) {
    const int width = static_cast<int>(std::lround(300 * scale)), height = static_cast<int>(std::lround(200 * scale));
    Image image{SurfacePtr(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)), width, height};
    const CairoPtr cr(cairo_create(image.surface.get()));
    cairo_scale(cr.get(), scale, scale);
    set_background(cr.get());
    draw_plot(cr.get(), plot, {0, 0, 300, 200}, {}, kMargins);
    cairo_surface_flush(image.surface.get());
    return image;
}

}  // namespace

TEST_CASE("ticks: a plain range gets 1-2-2.5-5 steps and covers the data", "[plot][ticks]") {
    for (auto [lo, hi] : {std::pair(0.0, 1.0), std::pair(-134.6, 134.6), std::pair(0.0, 2829.66), std::pair(-1750.0, 2830.0),
                          std::pair(0.013, 0.087), std::pair(3.0, 7.0)})
        for (int target : {3, 5, 8}) check_ticks(nice_ticks(lo, hi, target), lo, hi);
    const Ticks t = nice_ticks(-134.6, 134.6, 5);
    CHECK(t.step == Approx(50.0));
    CHECK(labels_of(t) == std::vector<std::string>{kMinusSign + "150", kMinusSign + "100", kMinusSign + "50", "0", "50", "100", "150"});
}

TEST_CASE("ticks: negative, tiny and huge ranges", "[plot][ticks]") {
    const Ticks negative = nice_ticks(-7.3, -2.1, 5);  // step 1: seven ticks, 13 % wasted (step 2: four ticks)
    check_ticks(negative, -7.3, -2.1);
    CHECK(labels_of(negative) == std::vector<std::string>{kMinusSign + "8", kMinusSign + "7", kMinusSign + "6", kMinusSign + "5",
                                                          kMinusSign + "4", kMinusSign + "3", kMinusSign + "2"});

    const Ticks tiny = nice_ticks(1e-12, 3e-12, 5);  // step 5e-13, printed in units of 1e-12
    check_ticks(tiny, 1e-12, 3e-12);
    CHECK(tiny.exponent == -12);
    CHECK(labels_of(tiny) == std::vector<std::string>{"1.0", "1.5", "2.0", "2.5", "3.0"});

    const Ticks huge = nice_ticks(0.0, 2.6e9, 5);  // step 5e8, printed in units of 1e9
    check_ticks(huge, 0.0, 2.6e9);
    CHECK(huge.exponent == 9);
    CHECK(labels_of(huge) == std::vector<std::string>{"0.0", "0.5", "1.0", "1.5", "2.0", "2.5", "3.0"});

    const Ticks reversed = nice_ticks(10.0, -10.0, 4);
    check_ticks(reversed, -10.0, 10.0);
}

TEST_CASE("ticks: a constant, a single point and no finite data still give an axis", "[plot][ticks]") {
    const Ticks constant = nice_ticks(5.0, 5.0, 5);  // widened by 10 % of the value: [4.5, 5.5]
    check_ticks(constant, 4.5, 5.5);
    CHECK(constant.lo < 5.0);
    CHECK(constant.hi > 5.0);
    const Ticks zero = nice_ticks(0.0, 0.0, 5);  // [-1, 1]
    check_ticks(zero, -1.0, 1.0);
    const Ticks negative_point = nice_ticks(-3e-7, -3e-7, 5);
    check_ticks(negative_point, -3.3e-7, -2.7e-7);
    const Ticks nothing = nice_ticks(NAN, INFINITY, 5);
    check_ticks(nothing, 0.0, 1.0);
    const Ticks within = nice_ticks_within(0.101, 0.104, 5);  // a range narrower than any widened step
    CHECK(within.values.size() >= 2);
    for (double v : within.values) CHECK((v >= 0.101 - 1e-12 && v <= 0.104 + 1e-12));
}

TEST_CASE("ticks: the crank angle's fixed ticks and labels without -0", "[plot][ticks]") {
    const Ticks angle = fixed_ticks(0.0, 360.0, 90.0);
    CHECK(angle.values == std::vector<double>{0, 90, 180, 270, 360});
    CHECK(labels_of(angle) == std::vector<std::string>{"0", "90", "180", "270", "360"});
    Ticks t;
    t.decimals = 1;
    CHECK(tick_label(-1e-17, t) == "0.0");
    t.decimals = 2;
    CHECK(tick_label(-0.25, t) == kMinusSign + "0.25");
}

TEST_CASE("plot: a curve is drawn where its values are, at any scale", "[plot][pixels]") {
    // (At least two pixels per point, so that a 1 pt line covers whole pixels.)
    for (double scale : {2.0, 300.0 / 72.0}) {
        Plot plot = fixed_plot();
        Series horizontal;  // y = 7.5 across: page y = 10 + 160 (1 - 0.75) = 50 pt
        horizontal.x = {0, 10};
        horizontal.y = {7.5, 7.5};
        horizontal.colour = kBalancedColour;
        Series vertical;  // x = 2 from y = 0 to 5: page x = 40 + 250 * 0.2 = 90 pt, y from 170 to 90 pt
        vertical.x = {2, 2};
        vertical.y = {0, 5};
        vertical.colour = kInitialColour;
        plot.series = {horizontal, vertical};
        const Image image = render_image(plot, scale);
        auto px = [&](double points) { return static_cast<int>(std::lround(points * scale)); };
        INFO("scale " << scale);
        CHECK(colour_near(image, px(165), px(50), kBalancedColour));
        CHECK(colour_near(image, px(280), px(50), kBalancedColour));
        CHECK_FALSE(colour_near(image, px(165), px(56), kBalancedColour));
        CHECK_FALSE(colour_near(image, px(165), px(44), kBalancedColour));
        CHECK(colour_near(image, px(90), px(130), kInitialColour));
        CHECK(colour_near(image, px(90), px(100), kInitialColour));
        CHECK_FALSE(colour_near(image, px(90), px(80), kInitialColour));  // it ends at y = 5 (90 pt)
        CHECK_FALSE(colour_near(image, px(96), px(130), kInitialColour));
    }
}

TEST_CASE("plot: data beyond the axes is clipped to them", "[plot][pixels]") {
    Plot plot = fixed_plot();
    Series wild;  // from inside to far outside on every side
    wild.x = {5, 30, 5, -20, 5};
    wild.y = {5, 5, 40, 5, -30};
    wild.colour = kBalancedColour;
    wild.line_width = 2.0;
    plot.series = {wild};
    const Image image = render_image(plot, 2.0);
    int inside = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (distance(image.at(x, y), rgb(kBalancedColour)) >= 40) continue;
            const bool in_box = x >= 2 * 40 - 1 && x <= 2 * 290 + 1 && y >= 2 * 10 - 1 && y <= 2 * 170 + 1;
            if (!in_box) FAIL("a blue pixel outside the axes at " << x << ", " << y);
            ++inside;
        }
    CHECK(inside > 100);
}

TEST_CASE("plot: the legend avoids the data", "[plot][pixels]") {
    Plot plot;
    plot.x = {"x", 0, 10, true, 2, false};
    plot.y.label = "y";
    Series rising;  // y = x^2 / 10: from the bottom left to the top right, leaving the top left free
    for (int i = 0; i <= 100; ++i) rising.x.push_back(0.1 * i), rising.y.push_back(0.1 * i * 0.1 * i);
    rising.label = "initial";
    rising.colour = kInitialColour;
    plot.series = {rising};
    // The legend goes to the top left, the corner the curve leaves free: a pixel of its sample line is
    // left of the middle and in the upper quarter.
    const Image image = render_image(plot, 2.0);
    bool sample_top_left = false;
    for (int y = 2 * 12; y < 2 * 60; ++y)
        for (int x = 2 * 42; x < 2 * 120; ++x)
            if (distance(image.at(x, y), rgb(kInitialColour)) < 40) sample_top_left = true;
    CHECK(sample_top_left);
}

TEST_CASE("text: markup shorthands become sized spans", "[plot][text]") {
    // 8 pt text: a subscript at 0.7 x 8 pt = 5734 Pango units (1/1024 pt), lowered by 0.2 x 8 pt = 1638.
    CHECK(expand_markup("F_{sh}", 8.0) == "F<span size=\"5734\" rise=\"-1638\">sh</span>");
    CHECK(expand_markup("x^{2}", 10.0) == "x<span size=\"7168\" rise=\"3891\">2</span>");
    CHECK(expand_markup("a_b {c}", 8.0) == "a_b {c}");
    CHECK(escape_markup("a<b & c>") == "a&lt;b &amp; c&gt;");
}

TEST_CASE("text: a name from the input with an underscore is set as its first part with the rest as subscript",
          "[plot][text]") {
    CHECK(name_markup("P_ram") == "P_{ram}");
    CHECK(name_markup("B_coupler", true) == "<i>B</i>_{coupler}");
    CHECK(name_markup("O") == "O");
    CHECK(name_markup("G1", true) == "<i>G1</i>");
    CHECK(name_markup("E_a_b") == "E_{a_b}");  // only the first underscore opens the subscript
    CHECK(name_markup("A&B_{x}<") == "A&amp;B_{&#123;x&#125;&lt;}");  // escaped: braces stay text
    CHECK(name_markup("P_") == "P_");
    // The expanded markup has no underscore left: the subscript is a span.
    CHECK(expand_markup(name_markup("P_block"), 8.0) == "P<span size=\"5734\" rise=\"-1638\">block</span>");
}

TEST_CASE("text: the fonts resolve, and a missing family is detected", "[plot][text][fonts]") {
    CHECK_NOTHROW(require_fonts());
    CHECK(resolved_family(kPrimaryFamily) == kPrimaryFamily);
    CHECK(resolved_family(kMathFamily) == kMathFamily);
    // fontconfig substitutes something for a family it does not have: the check sees through that.
    const std::string substitute = resolved_family("Equibal No Such Family");
    CHECK(substitute != "Equibal No Such Family");
    // The trap of writing the size into the family: "Latin Modern Roman 8" is not Latin Modern Roman.
    CHECK(resolved_family("Latin Modern Roman 8") != "Latin Modern Roman 8");
}

TEST_CASE("text: a label lays out the same in points whatever the CTM", "[plot][text]") {
    double widths[2];
    int i = 0;
    for (double scale : {1.0, 300.0 / 72.0}) {
        const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 10, 10));
        const CairoPtr cr(cairo_create(surface.get()));
        cairo_scale(cr.get(), scale, scale);
        TextStyle style;
        style.size = 8.0;
        widths[i++] = measure_text(cr.get(), "Shaking torque \U0001D70F_{sh} [N m]", style).width;
    }
    CHECK(widths[0] == Approx(widths[1]).epsilon(1e-3));  // glyph extents come from FreeType at the device size
    CHECK(widths[0] > 40.0);  // about 5 em of 8 pt text at least
    CHECK(widths[0] < 120.0);
}

TEST_CASE("svg: ids and references get the figure's prefix", "[plot][svg]") {
    const std::string svg = "<symbol id=\"glyph0-1\"/><use xlink:href=\"#glyph0-1\"/><g clip-path=\"url(#clip1)\"/><clipPath id=\"clip1\"/>";
    CHECK(prefix_svg_ids(svg, "fig3") ==
          "<symbol id=\"fig3-glyph0-1\"/><use xlink:href=\"#fig3-glyph0-1\"/><g clip-path=\"url(#fig3-clip1)\"/><clipPath id=\"fig3-clip1\"/>");
}

// The SVG of a small fixed plot against the approved file; on a difference, the new output is written
// beside it as plot_small.svg.received to look at (and to approve by copying it over, by hand).
TEST_CASE("svg: approval of a small fixed plot", "[plot][svg][approval]") {
    Plot plot = fixed_plot();
    Series a;
    a.label = "initial";
    a.x = {0, 2, 4, 6, 8, 10};
    a.y = {1, 4, 6, 7, 6, 2};
    a.colour = kInitialColour;
    a.dash = kInitialDash;
    Series b = a;
    b.label = "balanced";
    b.y = {0.5, 1, 1.5, 1.2, 0.8, 0.5};
    b.colour = kBalancedColour;
    b.dash = kBalancedDash;
    b.marker = Marker::Circle;
    plot.series = {a, b};
    plot.legend = true;
    plot.panel_label = "(a)";
    plot.notes = {"peak reduced by 75.00" + std::string(kThinSpace) + "%"};
    Figure figure{"approval", "A small fixed plot", 300, 200, [plot](cairo_t* cr) {
                      draw_plot(cr, plot, {0, 0, 300, 200}, {}, kMargins);
                  }};
    const std::string svg = svg_bytes(figure, SvgMode::File);
    const equibal::test::Approval approval =
        equibal::test::check_approval(svg, fs::path(EQUIBAL_SOURCE_DIR) / "tests" / "approval" / "plot_small.svg");
    if (!approval.approved) FAIL(approval.message());
    CHECK(svg.find("<?xml") == 0);
    CHECK(svg_bytes(figure, SvgMode::Inline).find("<svg") == 0);
}

TEST_CASE("style: text in a design's colour reads on white (WCAG 4.5:1)", "[plot][style]") {
    // WCAG's own examples: black 21:1, white 1:1, #777777 about 4.48:1.
    CHECK(contrast_on_white({0, 0, 0}) == Approx(21.0));
    CHECK(contrast_on_white({1, 1, 1}) == Approx(1.0));
    CHECK(contrast_on_white({0x77 / 255.0, 0x77 / 255.0, 0x77 / 255.0}) == Approx(4.48).margin(0.01));
    CHECK(contrast_on_white(kInitialColour) < 4.5);  // the vermilion as it is
    // Darkened just enough: one step less would not read.
    const Colour vermilion = text_colour(kInitialColour);
    CHECK(contrast_on_white(vermilion) >= 4.5);
    CHECK(contrast_on_white({vermilion.r / 0.95, vermilion.g / 0.95, vermilion.b / 0.95}) < 4.5);
    // Already dark enough: unchanged.
    const Colour blue = text_colour(kBalancedColour);
    CHECK((blue.r == kBalancedColour.r && blue.g == kBalancedColour.g && blue.b == kBalancedColour.b));
}
