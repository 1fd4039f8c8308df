#pragma once
// A small plot layer on Cairo: one panel of axes with "nice" ticks, a light grid, lines with dash patterns
// and markers, a legend and notes placed where they cover no data, a panel label, and hooks to draw in data
// coordinates (a linkage under a locus, a cursor over a curve). It draws onto any cairo_t in points, so the
// same call fills a PDF, an SVG, a PNG or a region of an animation frame.
#include <functional>
#include <string>
#include <vector>

#include <cairo.h>

#include "style.hpp"

namespace equibal::render {

struct Rect {
    double x = 0, y = 0, width = 0, height = 0;  // [pt], y down the page
    double right() const { return x + width; }
    double bottom() const { return y + height; }
};

// Tick marks of one axis: the axis runs from `lo` to `hi`, ticks at `values` (a multiple of `step` each).
// Labels print value / 10^exponent with `decimals` digits after the point; a non-zero exponent is shown
// once at the axis ("x10^3"), so that labels stay short for huge and tiny ranges.
struct Ticks {
    double lo = 0, hi = 1, step = 1;
    std::vector<double> values;
    int decimals = 0;
    int exponent = 0;
};

// Ticks at 1, 2, 2.5 or 5 times a power of ten, about `target` of them, covering [lo, hi] (the axis is
// widened to the outer ticks). Copes with lo > hi, a constant (lo == hi) and non-finite input.
Ticks nice_ticks(double lo, double hi, int target = 5);
// Ticks inside the fixed range [lo, hi] (not widened), about `target` of them.
Ticks nice_ticks_within(double lo, double hi, int target = 5);
// Ticks every `step` from lo to hi, the range kept (crank angle: 0 to 360 every 90).
Ticks fixed_ticks(double lo, double hi, double step);
// A tick's label: a real minus, `decimals` digits, value / 10^exponent.
std::string tick_label(double value, const Ticks& ticks);

// CentreOfMass: the engineering symbol, a circle with two opposite quarters filled.
enum class Marker { None, Circle, Square, Triangle, Diamond, CentreOfMass };

struct Series {
    std::string label;  // legend entry (markup, text.hpp); empty: not in the legend
    std::vector<double> x, y;
    Colour colour = okabe_ito::kBlack;
    Dash dash = kSolid;
    double line_width = kDataLineWidth;  // 0: no line (markers only)
    Marker marker = Marker::None;
    double marker_size = 3.5;  // [pt], the marker's width
    bool marker_filled = true;
    std::vector<int> marker_at;  // indices of the points that get a marker; empty with a marker: every point
};

struct AxisSpec {
    std::string label;  // markup, units in brackets: "Crank angle 𝜑 [°]"
    // The range: automatic (nice ticks around the data) unless both are given.
    double min = 0, max = 0;
    bool fixed = false;
    double step = 0;          // > 0 with a fixed range: ticks every step
    bool include_zero = false; // the automatic range reaches zero
    // A quantity in a unit of mass (a force, a torque): its magnitude is anything. Its ticks then print
    // 1 to 999 times a power of ten that is a multiple of 3, and the layout keeps room for that power
    // whether it shows or not, so that a linkage and the same one with every mass times 1000^k draw the
    // same figure but for the power of ten (issue 21).
    bool any_magnitude = false;
};

// A map from data to the page, as draw_plot laid the panel out.
struct Frame {
    Rect box;  // the axes' rectangle [pt]
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range shown
    double px(double x) const { return box.x + (x - x0) / (x1 - x0) * box.width; }
    double py(double y) const { return box.bottom() - (y - y0) / (y1 - y0) * box.height; }
    double scale_x() const { return box.width / (x1 - x0); }  // [pt per data unit]
    double scale_y() const { return box.height / (y1 - y0); }
};

// A box to keep clear of data, drawn by the plot where it fits best (e.g. a legend or notes).
enum class Corner { Auto, TopLeft, TopRight, BottomLeft, BottomRight };

struct Plot {
    AxisSpec x, y;
    std::vector<Series> series;
    std::string panel_label;          // "(a)", set at the panel's top-left, outside the axes
    std::vector<std::string> notes;   // lines of markup in a free corner inside the axes (e.g. a reduction)
    bool legend = true;               // the series' labels inside the axes, where they cover no data
    Corner legend_corner = Corner::Auto;
    bool legend_above = false;        // the legend in a row above the axes instead (a crowded drawing)
    // Points (data coordinates) that the legend and notes must not cover besides the series: what the
    // underlay and overlay draw.
    std::vector<std::pair<double, double>> keep_clear;
    bool equal_scale = false;         // one data unit is as long on both axes (loci, linkages)
    double headroom = 0.0;            // extra room above the data, as a fraction of its range
    std::vector<double> x_markers;    // vertical reference lines (e.g. the current crank angle)
    // Drawn in the axes (clipped), under the series and over it, with the frame mapping data to points.
    std::function<void(cairo_t*, const Frame&)> underlay, overlay;
};

struct PlotStyle {
    double label_size = kLabelSize;
    double tick_label_size = kTickLabelSize;
};

// Fixed margins between the outer box and the axes (e.g. to align panels); negative: computed from the
// labels. All [pt].
struct Margins {
    double left = -1, right = -1, top = -1, bottom = -1;
};

// Draws `plot` filling `outer` (labels included) and returns where its axes are.
Frame draw_plot(cairo_t* cr, const Plot& plot, const Rect& outer, const PlotStyle& style = {},
                const Margins& margins = {});

// The margins draw_plot would compute for `plot` in `outer`: panels side by side take the largest of
// theirs so that their axes line up.
Margins plot_margins(cairo_t* cr, const Plot& plot, const Rect& outer, const PlotStyle& style = {});

// A legend's entries in a row (horizontal) or a column, with no frame, its top-left at (x, y); returns
// its size. For a legend shared by several panels.
struct LegendEntry {
    std::string label;
    Colour colour;
    Dash dash;
    double line_width = kDataLineWidth;
    Marker marker = Marker::None;
    bool marker_filled = true;
};
Rect legend_size(cairo_t* cr, const std::vector<LegendEntry>& entries, bool horizontal, const PlotStyle& style);
Rect draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double x, double y, bool horizontal,
                 const PlotStyle& style, bool framed = false);
std::vector<LegendEntry> legend_entries(const std::vector<Series>& series);

// What draw_plot drew, for tests that read a figure's data back: while a PlotRecorder lives, every
// draw_plot on its thread appends the frame it laid out and, per series, the points it passed to Cairo (in
// the user space of the frame: map them back with the frame to get data), and the notes it set.
struct DrawnSeries {
    std::string label;
    Colour colour;
    Dash dash;
    std::vector<double> x, y;  // [pt], as stroked: finite points only
};
struct DrawnPlot {
    Frame frame;
    Rect outer;                      // the rectangle the plot filled, labels included
    Ticks x_ticks, y_ticks;          // the ticks it drew (values, label format, exponent)
    std::vector<Rect> exponent_boxes;  // where the axes' powers of ten are set (none without one)
    std::string panel_label, x_label, y_label;
    double panel_label_bottom = 0;   // [pt] the panel label's bottom edge (its left edge is outer.x)
    std::vector<DrawnSeries> series;
    std::vector<std::string> notes;  // empty when the plot had none or no room for them
    Rect notes_box;                  // where the notes' white box is, when there are notes
    double notes_padding = 0, notes_line_height = 0;  // [pt] the text's inset in that box, its line pitch
};
// A legend drawn by draw_legend (a panel's own or one shared by a row of panels).
struct DrawnLegend {
    Rect box;
    bool horizontal = false;
    std::vector<LegendEntry> entries;
    std::vector<double> sample_x, middle_y;  // [pt] where each entry's line sample starts, its height
    double sample_length = 0, sample_gap = 0;  // [pt] the sample's length, then the gap to the label
};
class PlotRecorder {
public:
    PlotRecorder();
    ~PlotRecorder();
    PlotRecorder(const PlotRecorder&) = delete;
    PlotRecorder& operator=(const PlotRecorder&) = delete;
    const std::vector<DrawnPlot>& plots() const { return plots_; }
    const std::vector<DrawnLegend>& legends() const { return legends_; }

private:
    friend Frame draw_plot(cairo_t*, const Plot&, const Rect&, const PlotStyle&, const Margins&);
    friend Rect draw_legend(cairo_t*, const std::vector<LegendEntry>&, double, double, bool, const PlotStyle&, bool);
    std::vector<DrawnPlot> plots_;
    std::vector<DrawnLegend> legends_;
    PlotRecorder* previous_;
};

// Drawing helpers shared with the figures.
void set_colour(cairo_t* cr, const Colour& colour, double alpha = 1.0);
void set_dash(cairo_t* cr, const Dash& dash);
void draw_marker(cairo_t* cr, Marker marker, double x, double y, double size, const Colour& colour, bool filled);

}  // namespace equibal::render
