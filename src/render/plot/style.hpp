#pragma once
// The look of every figure, frame and report page: one palette, one set of line widths and dashes, one font.
// Figures, the animation's overlays and the reports all read these constants, so that a curve of the
// balanced design is the same blue solid line wherever it appears.
//
// Units: lengths in PostScript points (1 pt = 1/72 in), the unit of Cairo's PDF and SVG surfaces; colours
// as sRGB components in [0, 1].
#include <array>
#include <cmath>
#include <string_view>

namespace equibal::render {

struct Colour {
    double r, g, b;
};

// The Okabe-Ito palette (Okabe & Ito, "Color Universal Design", 2008): eight colours that stay distinct
// for the common forms of colour blindness. Each curve also has its own dash pattern (below), so a figure
// survives grey printing too.
namespace okabe_ito {
inline constexpr Colour kBlack{0.0, 0.0, 0.0};
inline constexpr Colour kOrange{230 / 255.0, 159 / 255.0, 0 / 255.0};
inline constexpr Colour kSkyBlue{86 / 255.0, 180 / 255.0, 233 / 255.0};
inline constexpr Colour kBluishGreen{0 / 255.0, 158 / 255.0, 115 / 255.0};
inline constexpr Colour kYellow{240 / 255.0, 228 / 255.0, 66 / 255.0};
inline constexpr Colour kBlue{0 / 255.0, 114 / 255.0, 178 / 255.0};
inline constexpr Colour kVermillion{213 / 255.0, 94 / 255.0, 0 / 255.0};
inline constexpr Colour kReddishPurple{204 / 255.0, 121 / 255.0, 167 / 255.0};
}  // namespace okabe_ito

// The two designs every figure compares: the initial guess z0 (vermillion, dashed) and the optimum
// (blue, solid). The paper's Fig. 3 draws the initial dashed and the balanced solid; we keep that.
// WCAG 2's contrast ratio of a colour against white (1 to 21); text needs 4.5.
inline double contrast_on_white(const Colour& c) {
    auto linear = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
    const double luminance = 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
    return 1.05 / (luminance + 0.05);
}
// `c`, darkened in steps of 5 % until text in it reads on white (4.5:1): the vermilion, 3.9:1 as it is,
// becomes 5.1:1; the blue (5.2:1) stays.
inline Colour text_colour(Colour c) {
    while (contrast_on_white(c) < 4.5) c = {0.95 * c.r, 0.95 * c.g, 0.95 * c.b};
    return c;
}

inline constexpr Colour kInitialColour = okabe_ito::kVermillion;
inline constexpr Colour kBalancedColour = okabe_ito::kBlue;
// Further series (e.g. the kinematic groups, which do not depend on the design), in this order: the palette's
// colours but the designs' and the yellow (too light on white), each series k with colour k mod 5 and dash
// k mod 3, so that fifteen series stay apart.
inline constexpr std::array<Colour, 5> kSeriesColours = {okabe_ito::kBlack, okabe_ito::kBluishGreen,
                                                         okabe_ito::kReddishPurple, okabe_ito::kOrange,
                                                         okabe_ito::kSkyBlue};
// The linkage itself when drawn under the data (links, joints, the slide guide).
inline constexpr Colour kLinkageColour{0.35, 0.35, 0.35};
inline constexpr Colour kBarColour{0.72, 0.72, 0.72};    // a link's bar
inline constexpr Colour kPlateColour{0.88, 0.88, 0.88};  // a link with three or more points, under its bars
inline constexpr Colour kTextColour{0.0, 0.0, 0.0};
inline constexpr Colour kAxisColour{0.0, 0.0, 0.0};
inline constexpr Colour kGridColour{0.86, 0.86, 0.86};
inline constexpr Colour kBackgroundColour{1.0, 1.0, 1.0};

// Line widths [pt]: data lines 1 pt and axes 0.5 pt, as journals ask for (lines thinner than ~0.25 pt
// vanish in print).
inline constexpr double kDataLineWidth = 1.0;
inline constexpr double kAxisLineWidth = 0.5;
inline constexpr double kGridLineWidth = 0.3;
inline constexpr double kTickLength = 2.5;
inline constexpr double kLinkLineWidth = 2.0;  // the links of a drawn linkage

// Dash patterns [pt], on/off lengths; empty is solid. Distinct enough to tell apart at 1 pt in grey.
struct Dash {
    std::array<double, 4> lengths;
    int count;  // used entries of `lengths`; 0 = solid
};
inline constexpr Dash kSolid{{0, 0, 0, 0}, 0};
inline constexpr Dash kDashed{{4.0, 2.0, 0, 0}, 2};
inline constexpr Dash kDotted{{1.0, 1.5, 0, 0}, 2};
inline constexpr Dash kDashDot{{4.0, 1.5, 1.0, 1.5}, 4};
inline constexpr Dash kInitialDash = kDashed;
inline constexpr Dash kBalancedDash = kSolid;
inline constexpr std::array<Dash, 3> kSeriesDashes = {kSolid, kDashed, kDashDot};

// Text: Latin Modern, as the LaTeX documents the figures go into. The family list needs the comma:
// "Latin Modern Roman 8" would parse "Roman" as a style and silently fall back to another font. Latin
// Modern Roman has no lowercase Greek; Pango takes those glyphs from Latin Modern Math (see text.hpp).
inline constexpr std::string_view kFontFamily = "Latin Modern Roman,Latin Modern Math";
inline constexpr std::string_view kPrimaryFamily = "Latin Modern Roman";
inline constexpr std::string_view kMathFamily = "Latin Modern Math";
inline constexpr double kLabelSize = 8.0;      // axis labels, legend [pt]
inline constexpr double kTickLabelSize = 7.0;  // tick labels, annotations [pt]
inline constexpr double kPanelLabelSize = 8.0; // (a), (b), (c)
inline constexpr double kSubscriptScale = 0.7; // a subscript's size relative to its text

// The Greek letters of the paper's symbols, as Latin Modern Math's math italic (U+1D6FC ...), as LaTeX
// typesets them; capitals (Pi) upright from Latin Modern Roman, as LaTeX's \Pi.
namespace greek {
inline constexpr std::string_view kTau = "\U0001D70F";     // tau (torque)
inline constexpr std::string_view kAlpha = "\U0001D6FC";   // alpha (a link's angular acceleration)
inline constexpr std::string_view kTheta = "\U0001D703";   // theta
inline constexpr std::string_view kOmega = "\U0001D714";   // omega
inline constexpr std::string_view kNu = "\U0001D708";      // nu (the weight of Eq. 8)
inline constexpr std::string_view kVarphi = "\U0001D711";  // varphi (the crank angle of Eq. 3)
inline constexpr std::string_view kPi = "\u03A0";          // Pi (the dimensionless groups)
}  // namespace greek
inline constexpr std::string_view kMinus = "\u2212";       // a real minus sign for negative numbers
inline constexpr std::string_view kThinSpace = "\u2009";   // between a number and its unit: "N m"
inline constexpr std::string_view kDegree = "\u00B0";

// Physical sizes. A figure is drawn at the size it is printed, so LaTeX includes it at 100 % and its
// 8 pt text stays 8 pt.
inline constexpr double kPointsPerMillimetre = 72.0 / 25.4;
inline constexpr double mm(double millimetres) { return millimetres * kPointsPerMillimetre; }

// A journal's (or a slide's) column widths: a one-panel figure takes one column, a figure of several
// panels in a row the full text width.
struct SizePreset {
    std::string_view name;
    double single_column_mm;  // one panel
    double double_column_mm;  // panels in a row
    double label_size, tick_label_size;  // [pt]
    double row_aspect = 0.34;    // height / width of a row of panels (Fig. 3)
    double panel_aspect = 0.74;  // height / width of one panel
};
inline constexpr std::array<SizePreset, 4> kSizePresets = {{
    {"springer", 84.0, 174.0, kLabelSize, kTickLabelSize, 0.34, 0.74},
    {"ieee", 88.9, 182.0, kLabelSize, kTickLabelSize, 0.34, 0.74},
    {"elsevier", 90.0, 190.0, kLabelSize, kTickLabelSize, 0.34, 0.74},
    // A 16:9 Beamer slide is 160 mm x 90 mm with 11 pt body text: larger labels, one panel on most of
    // the slide's height, a row of panels across it, taller so that the larger labels fit.
    {"slide", 100.0, 150.0, 10.0, 9.0, 0.46, 0.66},
}};
inline constexpr SizePreset kDefaultPreset = kSizePresets[0];

// PNG resolution [dots per inch]: what journals ask for line art with text.
inline constexpr int kDefaultDpi = 300;

}  // namespace equibal::render
