#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "numbers.hpp"
#include "text.hpp"

namespace equibal::render {

namespace {

// Gaps between the parts of a panel [pt].
constexpr double kTickLabelGap = 2.0;   // tick to its label
constexpr double kAxisLabelGap = 3.0;   // tick labels to the axis label
constexpr double kInset = 3.0;          // a legend or notes box from the axes' frame
constexpr double kBoxPadding = 2.5;     // inside a legend or notes box
constexpr double kLegendSample = 14.0;  // the line drawn before a legend label
constexpr double kLegendGap = 3.0;      // sample to label
constexpr double kLegendColumnGap = 9.0;  // between entries of a horizontal legend
constexpr double kXTickSpacing = 45.0;    // about one tick per this length of axis
constexpr double kYTickSpacing = 22.0;

// Step in {1, 2, 2.5, 5} x 10^k nearest above `raw`.
double nice_step(double raw) {
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double fraction = raw / magnitude;
    for (double nice : {1.0, 2.0, 2.5, 5.0})
        if (fraction <= nice * (1 + 1e-9)) return nice * magnitude;
    return 10.0 * magnitude;
}

// The data range to show: [lo, hi] ordered, finite and not empty.
void sanitise(double& lo, double& hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
        if (std::isfinite(lo)) hi = lo;
        else if (std::isfinite(hi)) lo = hi;
        else lo = 0.0, hi = 1.0;
    }
    if (lo > hi) std::swap(lo, hi);
    const double scale = std::max(std::abs(lo), std::abs(hi));
    if (hi - lo <= 1e-12 * scale || scale == 0.0) {  // a constant, or a single point
        const double half = scale == 0.0 ? 1.0 : 0.1 * scale;
        const double centre = 0.5 * (lo + hi);
        lo = centre - half;
        hi = centre + half;
    }
}

// Digits after the point that print `step` (in units of 10^exponent) exactly.
int decimals_for(double step) {
    for (int d = 0; d < 12; ++d) {
        const double scaled = step * std::pow(10.0, d);
        if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
    }
    return 12;
}

// Labels print value / 10^exponent: an exponent for huge and tiny ticks keeps them short.
void finish_labels(Ticks& t) {
    double largest = 0.0;
    for (double v : t.values) largest = std::max(largest, std::abs(v));
    t.exponent = 0;
    if (largest >= 1e5 || (largest > 0.0 && largest < 1e-3)) t.exponent = static_cast<int>(std::floor(std::log10(largest)));
    t.decimals = decimals_for(t.step / std::pow(10.0, t.exponent));
}

// An axis of any magnitude (AxisSpec::any_magnitude): labels 1 to 999 times 10^(3k). The nudge keeps a
// largest tick of 1000 (or 0.999999999999 of it, after a unit of mass of 1e-3) on the same side.
void engineering_labels(Ticks& t) {
    double largest = 0.0;
    for (double v : t.values) largest = std::max(largest, std::abs(v));
    t.exponent = largest > 0.0 ? 3 * static_cast<int>(std::floor((std::log10(largest) + 1e-9) / 3.0)) : 0;
    t.decimals = decimals_for(t.step / std::pow(10.0, t.exponent));
}

void add_values(Ticks& t, double from, double to) {
    const long first = std::lround(std::ceil(from / t.step - 1e-9)), last = std::lround(std::floor(to / t.step + 1e-9));
    for (long k = first; k <= last; ++k) {
        const double v = static_cast<double>(k) * t.step;
        t.values.push_back(v == 0.0 ? 0.0 : v);  // no "-0"
    }
}

Rect inflate(const Rect& r, double by) { return {r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by}; }

bool contains(const Rect& r, double x, double y) { return x >= r.x && x <= r.right() && y >= r.y && y <= r.bottom(); }

bool intersects(const Rect& a, const Rect& b) {
    return a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom();
}

// Points along every series, in page coordinates, no further apart than `spacing`: what a box must not cover.
std::vector<std::pair<double, double>> sample_points(const Plot& plot, const Frame& f, double spacing) {
    std::vector<std::pair<double, double>> points;
    for (const Series& s : plot.series) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t i = 0; i < n; ++i) {
            const double x = f.px(s.x[i]), y = f.py(s.y[i]);
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            points.emplace_back(x, y);
            if (i + 1 < n && s.line_width > 0.0) {
                const double x2 = f.px(s.x[i + 1]), y2 = f.py(s.y[i + 1]);
                const double length = std::hypot(x2 - x, y2 - y);
                const int steps = std::isfinite(length) ? static_cast<int>(std::min(length / spacing, 1000.0)) : 0;
                for (int k = 1; k < steps; ++k) {
                    const double t = static_cast<double>(k) / steps;
                    points.emplace_back(x + t * (x2 - x), y + t * (y2 - y));
                }
            }
        }
    }
    for (const auto& [x, y] : plot.keep_clear) points.emplace_back(f.px(x), f.py(y));
    return points;
}

int covered(const std::vector<std::pair<double, double>>& points, const Rect& r) {
    int count = 0;
    for (const auto& [x, y] : points) count += contains(r, x, y) ? 1 : 0;
    return count;
}

// Where a box of `size` may go inside the axes, in order of preference.
std::vector<Rect> candidates(const Rect& box, double width, double height, Corner corner) {
    const double left = box.x + kInset, right = box.right() - kInset - width;
    const double top = box.y + kInset, bottom = box.bottom() - kInset - height;
    const double centre = box.x + 0.5 * (box.width - width), middle = box.y + 0.5 * (box.height - height);
    switch (corner) {
        case Corner::TopLeft: return {{left, top, width, height}};
        case Corner::TopRight: return {{right, top, width, height}};
        case Corner::BottomLeft: return {{left, bottom, width, height}};
        case Corner::BottomRight: return {{right, bottom, width, height}};
        case Corner::Auto: break;
    }
    std::vector<Rect> places = {{right, top, width, height},   {left, top, width, height},
                                {centre, top, width, height},  {right, bottom, width, height},
                                {left, bottom, width, height}, {centre, bottom, width, height},
                                {right, middle, width, height}, {left, middle, width, height}};
    // Then anywhere on a grid: inside a closed locus, between curves.
    constexpr int kGrid = 8;
    for (int i = 1; i < kGrid; ++i)
        for (int k = 1; k < kGrid; ++k)
            places.push_back({left + (right - left) * k / kGrid, top + (bottom - top) * i / kGrid, width, height});
    return places;
}

struct TextLines {
    std::vector<std::string> lines;
    double width = 0, line_height = 0;
};

TextLines measure_lines(cairo_t* cr, const std::vector<std::string>& lines, double size) {
    TextLines t{lines, 0, 0};
    TextStyle style;
    style.size = size;
    style.v = VAlign::Top;
    for (const std::string& line : lines) {
        const TextBox b = measure_text(cr, line, style);
        t.width = std::max(t.width, b.width);
        t.line_height = std::max(t.line_height, b.height);
    }
    return t;
}

// Everything draw_plot decides before it draws.
struct Layout {
    Frame frame;
    Ticks x_ticks, y_ticks;
    Margins margins;
    Rect legend, notes;
    bool has_legend = false, has_notes = false;
    int covered_points = 0;
};

void data_range(const Plot& plot, bool along_x, double& lo, double& hi) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const Series& s : plot.series)
        for (double v : along_x ? s.x : s.y)
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const AxisSpec& axis = along_x ? plot.x : plot.y;
    if (axis.include_zero) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
}

Ticks labelled_for(const AxisSpec& axis, Ticks t) {
    if (axis.any_magnitude) engineering_labels(t);
    return t;
}

Ticks axis_ticks(const AxisSpec& axis, double lo, double hi, double length, double spacing, bool tight) {
    if (axis.fixed) {
        if (axis.step > 0) return labelled_for(axis, fixed_ticks(axis.min, axis.max, axis.step));
        return labelled_for(axis, nice_ticks_within(axis.min, axis.max, std::clamp(static_cast<int>(length / spacing), 2, 8)));
    }
    const int target = std::clamp(static_cast<int>(length / spacing), 2, 8);
    return labelled_for(axis, tight ? nice_ticks_within(lo, hi, target) : nice_ticks(lo, hi, target));
}

double widest_label(cairo_t* cr, const Ticks& t, double size) {
    TextStyle style;
    style.size = size;
    double width = 0.0;
    for (double v : t.values) width = std::max(width, measure_text(cr, tick_label(v, t), style).width);
    return width;
}


// The layout of `plot` in `outer` with `headroom` above the data and `footroom` below it (fractions of the
// data range).
Layout lay_out(cairo_t* cr, const Plot& plot, const Rect& outer, const PlotStyle& style, const Margins& fixed,
               double headroom, double footroom = 0.0) {
    TextStyle tick_style;
    tick_style.size = style.tick_label_size;
    TextStyle label_style;
    label_style.size = style.label_size;
    const double tick_height = measure_text(cr, "0", tick_style).height;
    const double label_height = plot.x.label.empty() ? 0.0 : measure_text(cr, plot.x.label, label_style).height;
    const double y_label_height = plot.y.label.empty() ? 0.0 : measure_text(cr, plot.y.label, label_style).height;
    const double panel_height = plot.panel_label.empty() ? 0.0 : measure_text(cr, plot.panel_label, label_style).height;
    const std::vector<LegendEntry> entries = plot.legend ? legend_entries(plot.series) : std::vector<LegendEntry>{};
    const double legend_row = plot.legend_above && !entries.empty() ? legend_size(cr, entries, true, style).height + 1.0 : 0.0;

    double x_lo, x_hi, y_lo, y_hi;
    data_range(plot, true, x_lo, x_hi);
    data_range(plot, false, y_lo, y_hi);
    sanitise(x_lo, x_hi);
    sanitise(y_lo, y_hi);
    if (plot.equal_scale) {  // a margin around a locus, since its range is not widened to nice ticks
        const double pad = 0.04 * std::max(x_hi - x_lo, y_hi - y_lo);
        x_lo -= pad, x_hi += pad, y_lo -= pad, y_hi += pad;
    }
    const double y_range = y_hi - y_lo;
    y_hi += headroom * y_range;
    y_lo -= footroom * y_range;

    Layout L;
    Margins& m = L.margins;
    // Vertical margins first: they fix the axes' height, which sets how many y ticks fit.
    m.bottom = fixed.bottom >= 0 ? fixed.bottom
                                 : kTickLength + kTickLabelGap + tick_height + (label_height > 0 ? kAxisLabelGap + label_height : 0.0);
    const double height_guess = outer.height - m.bottom - std::max(panel_height, tick_height) - legend_row;
    Ticks y_ticks = axis_ticks(plot.y, y_lo, y_hi, height_guess, kYTickSpacing, plot.equal_scale);
    // Above the axes: the panel label or the exponent, clear of the top tick label's upper half.
    const double above = std::max(panel_height, y_ticks.exponent != 0 || plot.y.any_magnitude ? tick_height : 0.0);
    m.top = fixed.top >= 0 ? fixed.top : legend_row + (above > 0 ? above + 0.5 * tick_height + 1.0 : 0.5 * tick_height + 1.0);

    // Horizontal margins: the y tick labels' width, then the x ticks across what is left.
    m.left = fixed.left >= 0 ? fixed.left
                             : kTickLength + kTickLabelGap + widest_label(cr, y_ticks, style.tick_label_size) +
                                   (y_label_height > 0 ? kAxisLabelGap + y_label_height : 0.0);
    const double width_guess = outer.width - m.left - 8.0;
    Ticks x_ticks = axis_ticks(plot.x, x_lo, x_hi, width_guess, kXTickSpacing, plot.equal_scale);
    if (fixed.right >= 0) {
        m.right = fixed.right;
    } else {
        const double last = x_ticks.values.empty() ? 0.0 : measure_text(cr, tick_label(x_ticks.values.back(), x_ticks), tick_style).width;
        // An axis of any magnitude keeps room for the widest power of ten it could print (two digits and a minus).
        const double exponent_width =
            std::max(x_ticks.exponent != 0 ? measure_text(cr, power_of_ten_markup(x_ticks.exponent), tick_style).width : 0.0,
                     plot.x.any_magnitude ? measure_text(cr, power_of_ten_markup(-88), tick_style).width : 0.0);
        m.right = std::max(0.5 * last + 1.0, exponent_width > 0.0 ? exponent_width + 2.0 : 2.0);
    }

    Frame& f = L.frame;
    f.box = {outer.x + m.left, outer.y + m.top, outer.width - m.left - m.right, outer.height - m.top - m.bottom};
    if (plot.equal_scale) {
        // Widen the range of the axis with the larger scale so that both have the smaller one.
        const double scale = std::min(f.box.width / (x_hi - x_lo), f.box.height / (y_hi - y_lo));
        const double x_half = 0.5 * f.box.width / scale, y_half = 0.5 * f.box.height / scale;
        const double xc = 0.5 * (x_lo + x_hi), yc = 0.5 * (y_lo + y_hi);
        x_lo = xc - x_half, x_hi = xc + x_half, y_lo = yc - y_half, y_hi = yc + y_half;
        x_ticks = labelled_for(plot.x, nice_ticks_within(x_lo, x_hi, std::clamp(static_cast<int>(f.box.width / kXTickSpacing), 2, 8)));
        y_ticks = labelled_for(plot.y, nice_ticks_within(y_lo, y_hi, std::clamp(static_cast<int>(f.box.height / kYTickSpacing), 2, 8)));
        // Keep the ranges themselves (not the ticks') so the scales stay equal.
        x_ticks.lo = x_lo, x_ticks.hi = x_hi, y_ticks.lo = y_lo, y_ticks.hi = y_hi;
    }
    f.x0 = x_ticks.lo, f.x1 = x_ticks.hi, f.y0 = y_ticks.lo, f.y1 = y_ticks.hi;
    L.x_ticks = x_ticks;
    L.y_ticks = y_ticks;

    // Legend and notes: where they cover the fewest data points (none, ideally).
    const auto points = sample_points(plot, f, 1.5);
    if (!entries.empty() && plot.legend_above) {
        const Rect size = legend_size(cr, entries, true, style);
        L.legend = {f.box.x + 0.5 * (f.box.width - size.width), outer.y, size.width, size.height};
        L.has_legend = true;
    } else if (!entries.empty()) {
        const Rect size = legend_size(cr, entries, false, style);
        int best = std::numeric_limits<int>::max();
        for (const Rect& c : candidates(f.box, size.width, size.height, plot.legend_corner)) {
            const int n = covered(points, inflate(c, 1.0));
            if (n < best) best = n, L.legend = c;
        }
        L.has_legend = true;
        L.covered_points += best;
    }
    if (!plot.notes.empty()) {
        const TextLines lines = measure_lines(cr, plot.notes, style.tick_label_size);
        const double w = lines.width + 2 * kBoxPadding, h = lines.line_height * lines.lines.size() + 2 * kBoxPadding;
        int best = std::numeric_limits<int>::max();
        for (const Rect& c : candidates(f.box, w, h, Corner::Auto)) {
            if (L.has_legend && intersects(inflate(c, 1.0), L.legend)) continue;
            const int n = covered(points, inflate(c, 1.0));
            if (n < best) best = n, L.notes = c;
        }
        L.has_notes = best != std::numeric_limits<int>::max();
        if (L.has_notes) L.covered_points += best;
    }
    return L;
}

thread_local PlotRecorder* recorder = nullptr;

// `drawn`, when given, receives the points stroked (a recorder's copy).
void stroke_series(cairo_t* cr, const Series& s, const Frame& f, DrawnSeries* drawn) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.line_width > 0.0 && n >= 2) {
        cairo_new_path(cr);
        bool pen_down = false;
        for (std::size_t i = 0; i < n; ++i) {
            const double x = f.px(s.x[i]), y = f.py(s.y[i]);
            if (!std::isfinite(x) || !std::isfinite(y)) {
                pen_down = false;
                continue;
            }
            if (pen_down) cairo_line_to(cr, x, y);
            else cairo_move_to(cr, x, y);
            pen_down = true;
            if (drawn != nullptr) drawn->x.push_back(x), drawn->y.push_back(y);
        }
        set_colour(cr, s.colour);
        set_dash(cr, s.dash);
        cairo_set_line_width(cr, s.line_width);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        cairo_stroke(cr);
        set_dash(cr, kSolid);
    }
    if (s.marker != Marker::None) {
        auto mark = [&](std::size_t i) {
            if (i < n) draw_marker(cr, s.marker, f.px(s.x[i]), f.py(s.y[i]), s.marker_size, s.colour, s.marker_filled);
        };
        if (s.marker_at.empty())
            for (std::size_t i = 0; i < n; ++i) mark(i);
        else
            for (int i : s.marker_at) mark(static_cast<std::size_t>(i));
    }
}

void draw_box_background(cairo_t* cr, const Rect& r, bool framed) {
    cairo_rectangle(cr, r.x, r.y, r.width, r.height);
    set_colour(cr, kBackgroundColour);
    cairo_fill_preserve(cr);
    if (framed) {
        set_colour(cr, {0.75, 0.75, 0.75});
        cairo_set_line_width(cr, kGridLineWidth);
        cairo_stroke(cr);
    }
    cairo_new_path(cr);
}

// Returns where the powers of ten were set.
std::vector<Rect> draw_axes(cairo_t* cr, const Plot& plot, const Layout& L, const Rect& outer, const PlotStyle& style) {
    const Frame& f = L.frame;
    TextStyle tick_style;
    tick_style.size = style.tick_label_size;

    // Ticks outwards, labels beyond them.
    set_colour(cr, kAxisColour);
    cairo_set_line_width(cr, kAxisLineWidth);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    for (double v : L.x_ticks.values) {
        const double x = f.px(v);
        cairo_move_to(cr, x, f.box.bottom());
        cairo_line_to(cr, x, f.box.bottom() + kTickLength);
    }
    for (double v : L.y_ticks.values) {
        const double y = f.py(v);
        cairo_move_to(cr, f.box.x, y);
        cairo_line_to(cr, f.box.x - kTickLength, y);
    }
    cairo_stroke(cr);
    cairo_rectangle(cr, f.box.x, f.box.y, f.box.width, f.box.height);
    cairo_stroke(cr);

    tick_style.h = HAlign::Centre;
    tick_style.v = VAlign::Top;
    double tick_bottom = f.box.bottom() + kTickLength + kTickLabelGap;
    for (double v : L.x_ticks.values) {
        const TextBox b = draw_text(cr, tick_label(v, L.x_ticks), f.px(v), f.box.bottom() + kTickLength + kTickLabelGap, tick_style);
        tick_bottom = std::max(tick_bottom, f.box.bottom() + kTickLength + kTickLabelGap + b.height);
    }
    tick_style.h = HAlign::Right;
    tick_style.v = VAlign::Middle;
    for (double v : L.y_ticks.values) draw_text(cr, tick_label(v, L.y_ticks), f.box.x - kTickLength - kTickLabelGap, f.py(v), tick_style);

    // Exponents: at the top of the y axis, at the right end of the x axis.
    std::vector<Rect> exponent_boxes;
    auto exponent = [&](int power, double x, double y, HAlign h, VAlign v) {
        TextStyle e = tick_style;
        e.h = h;
        e.v = v;
        const TextBox b = draw_text(cr, power_of_ten_markup(power), x, y, e);
        exponent_boxes.push_back({x + b.left, y + b.top, b.width, b.height});
    };
    if (L.y_ticks.exponent != 0) exponent(L.y_ticks.exponent, f.box.x, f.box.y - 1.0, HAlign::Left, VAlign::Bottom);
    if (L.x_ticks.exponent != 0) exponent(L.x_ticks.exponent, f.box.right(), tick_bottom, HAlign::Right, VAlign::Top);

    TextStyle label_style;
    label_style.size = style.label_size;
    if (!plot.x.label.empty()) {
        label_style.h = HAlign::Centre;
        label_style.v = VAlign::Bottom;
        draw_text(cr, plot.x.label, f.box.x + 0.5 * f.box.width, outer.bottom(), label_style);
    }
    if (!plot.y.label.empty()) {
        label_style.h = HAlign::Centre;
        label_style.v = VAlign::Top;
        label_style.angle = std::numbers::pi / 2;
        draw_text(cr, plot.y.label, outer.x, f.box.y + 0.5 * f.box.height, label_style);
    }
    if (!plot.panel_label.empty()) {
        TextStyle panel;
        panel.size = style.label_size;
        panel.v = VAlign::Bottom;  // above the top tick label's upper half
        const double tick_half = 0.5 * measure_text(cr, "0", tick_style).height;
        draw_text(cr, plot.panel_label, outer.x, f.box.y - tick_half - 1.0, panel);
    }
    return exponent_boxes;
}

}  // namespace

Ticks nice_ticks(double lo, double hi, int target) {
    sanitise(lo, hi);
    Ticks t;
    // Of the steps 1, 2, 2.5, 5 x 10^k near the raw step, the one whose widened axis has about target + 1
    // ticks and wastes the least room beyond the data (each point of the fraction wasted counts two ticks).
    target = std::max(target, 1);
    const double raw = (hi - lo) / target;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double best_score = std::numeric_limits<double>::infinity();
    for (double scale : {0.1, 1.0, 10.0})
        for (double nice : {1.0, 2.0, 2.5, 5.0}) {
            const double step = nice * magnitude * scale;
            const double a = std::floor(lo / step + 1e-9) * step, b = std::ceil(hi / step - 1e-9) * step;
            const double count = std::round((b - a) / step) + 1;
            const double score = std::abs(count - (target + 1)) + 2.0 * (1.0 - (hi - lo) / (b - a));
            if (score < best_score - 1e-9) best_score = score, t.step = step;
        }
    t.lo = std::floor(lo / t.step + 1e-9) * t.step;
    t.hi = std::ceil(hi / t.step - 1e-9) * t.step;
    add_values(t, t.lo, t.hi);
    finish_labels(t);
    return t;
}

Ticks nice_ticks_within(double lo, double hi, int target) {
    sanitise(lo, hi);
    Ticks t;
    t.lo = lo;
    t.hi = hi;
    t.step = nice_step((hi - lo) / std::max(target, 1));
    add_values(t, lo, hi);
    if (t.values.size() < 2) {  // a narrow range between two ticks: halve the step until two fit
        for (int i = 0; i < 4 && t.values.size() < 2; ++i) {
            t.step = nice_step(t.step * 0.45);
            t.values.clear();
            add_values(t, lo, hi);
        }
    }
    finish_labels(t);
    return t;
}

Ticks fixed_ticks(double lo, double hi, double step) {
    sanitise(lo, hi);
    Ticks t;
    t.lo = lo;
    t.hi = hi;
    t.step = step > 0 && std::isfinite(step) ? step : nice_step((hi - lo) / 5);
    add_values(t, lo, hi);
    finish_labels(t);
    return t;
}

std::string tick_label(double value, const Ticks& ticks) {
    const double scaled = value / std::pow(10.0, ticks.exponent);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", ticks.decimals, std::abs(scaled));
    // A value that prints as zero is zero: no "-0".
    bool zero = true;
    for (const char* c = buffer; *c != '\0'; ++c)
        if (*c >= '1' && *c <= '9') zero = false;
    return (scaled < 0 && !zero ? std::string(kMinus) : std::string()) + buffer;
}

void set_colour(cairo_t* cr, const Colour& c, double alpha) {
    if (alpha >= 1.0) cairo_set_source_rgb(cr, c.r, c.g, c.b);
    else cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void set_dash(cairo_t* cr, const Dash& dash) { cairo_set_dash(cr, dash.lengths.data(), dash.count, 0.0); }

void draw_marker(cairo_t* cr, Marker marker, double x, double y, double size, const Colour& colour, bool filled) {
    const double h = 0.5 * size;
    cairo_new_path(cr);
    switch (marker) {
        case Marker::None: return;
        case Marker::CentreOfMass:
            cairo_arc(cr, x, y, h, 0, 2 * std::numbers::pi);
            set_colour(cr, kBackgroundColour);
            cairo_fill_preserve(cr);
            set_colour(cr, colour);
            set_dash(cr, kSolid);
            cairo_set_line_width(cr, 0.6);
            cairo_stroke(cr);
            // Quarters 1 and 3 (up-right and down-left on the page).
            for (double start : {-0.5 * std::numbers::pi, 0.5 * std::numbers::pi}) {
                cairo_move_to(cr, x, y);
                cairo_arc(cr, x, y, h, start, start + 0.5 * std::numbers::pi);
                cairo_close_path(cr);
            }
            cairo_fill(cr);
            return;
        case Marker::Circle: cairo_arc(cr, x, y, h, 0, 2 * std::numbers::pi); break;
        case Marker::Square: cairo_rectangle(cr, x - 0.85 * h, y - 0.85 * h, 1.7 * h, 1.7 * h); break;
        case Marker::Triangle:
            cairo_move_to(cr, x, y - 1.15 * h);
            cairo_line_to(cr, x + h, y + 0.58 * h);
            cairo_line_to(cr, x - h, y + 0.58 * h);
            cairo_close_path(cr);
            break;
        case Marker::Diamond:
            cairo_move_to(cr, x, y - 1.2 * h);
            cairo_line_to(cr, x + 0.9 * h, y);
            cairo_line_to(cr, x, y + 1.2 * h);
            cairo_line_to(cr, x - 0.9 * h, y);
            cairo_close_path(cr);
            break;
    }
    set_colour(cr, filled ? colour : kBackgroundColour);
    cairo_fill_preserve(cr);
    set_colour(cr, colour);
    set_dash(cr, kSolid);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
}

std::vector<LegendEntry> legend_entries(const std::vector<Series>& series) {
    std::vector<LegendEntry> entries;
    for (const Series& s : series)
        if (!s.label.empty())
            entries.push_back({s.label, s.colour, s.dash, s.line_width, s.marker, s.marker_filled});
    return entries;
}

Rect legend_size(cairo_t* cr, const std::vector<LegendEntry>& entries, bool horizontal, const PlotStyle& style) {
    TextStyle text;
    text.size = style.label_size;
    double width = 0, height = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const TextBox b = measure_text(cr, entries[i].label, text);
        const double w = kLegendSample + kLegendGap + b.width;
        if (horizontal) {
            width += w + (i > 0 ? kLegendColumnGap : 0.0);
            height = std::max(height, b.height);
        } else {
            width = std::max(width, w);
            height += b.height;
        }
    }
    return {0, 0, width + 2 * kBoxPadding, height + 2 * kBoxPadding};
}

Rect draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double x, double y, bool horizontal,
                 const PlotStyle& style, bool framed) {
    const Rect size = legend_size(cr, entries, horizontal, style);
    const Rect box{x, y, size.width, size.height};
    DrawnLegend* drawn = nullptr;
    if (recorder != nullptr)
        drawn = &recorder->legends_.emplace_back(DrawnLegend{box, horizontal, entries, {}, {}, kLegendSample, kLegendGap});
    if (framed) draw_box_background(cr, box, true);
    TextStyle text;
    text.size = style.label_size;
    text.v = VAlign::Top;
    double cx = x + kBoxPadding, cy = y + kBoxPadding;
    for (const LegendEntry& e : entries) {
        const TextBox b = measure_text(cr, e.label, text);
        const double mid = cy + 0.5 * b.height;
        if (drawn != nullptr) drawn->sample_x.push_back(cx), drawn->middle_y.push_back(mid);
        if (e.line_width > 0) {
            cairo_move_to(cr, cx, mid);
            cairo_line_to(cr, cx + kLegendSample, mid);
            set_colour(cr, e.colour);
            set_dash(cr, e.dash);
            cairo_set_line_width(cr, e.line_width);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
            cairo_stroke(cr);
            set_dash(cr, kSolid);
        }
        if (e.marker != Marker::None) draw_marker(cr, e.marker, cx + 0.5 * kLegendSample, mid, 3.5, e.colour, e.marker_filled);
        draw_text(cr, e.label, cx + kLegendSample + kLegendGap, cy, text);
        if (horizontal) cx += kLegendSample + kLegendGap + b.width + kLegendColumnGap;
        else cy += b.height;
    }
    return box;
}

Margins plot_margins(cairo_t* cr, const Plot& plot, const Rect& outer, const PlotStyle& style) {
    return lay_out(cr, plot, outer, style, {}, plot.headroom).margins;
}

PlotRecorder::PlotRecorder() : previous_(recorder) { recorder = this; }
PlotRecorder::~PlotRecorder() { recorder = previous_; }

Frame draw_plot(cairo_t* cr, const Plot& plot, const Rect& outer, const PlotStyle& style, const Margins& margins) {
    // Room above the data until the legend and notes cover none of it (an automatic y range only). (With
    // equal scales, room zooms out both axes: a few steps at most.)
    Layout L = lay_out(cr, plot, outer, style, margins, plot.headroom);
    const int steps = plot.equal_scale ? 4 : 12;
    if (!plot.y.fixed)
        for (int i = 1; i <= steps && L.covered_points > 0; ++i) {
            Layout next = lay_out(cr, plot, outer, style, margins, plot.headroom + 0.05 * i);
            if (next.covered_points < L.covered_points) L = next;
        }
    // A drawing still covered there (a tall linkage, whose links run through every corner: the shaper's
    // lever): room below the data too, or a little more above.
    if (!plot.y.fixed && plot.equal_scale)
        for (int i = 1; i <= 4 && L.covered_points > 0; ++i)
            for (const auto& [head, foot] : {std::pair{plot.headroom + 0.05 * (steps + i), 0.0}, std::pair{plot.headroom, 0.05 * i}}) {
                Layout next = lay_out(cr, plot, outer, style, margins, head, foot);
                if (next.covered_points < L.covered_points) L = next;
            }
    const Frame& f = L.frame;

    cairo_save(cr);
    // Grid under everything, at the ticks; the zero line a little darker, as a reference.
    cairo_set_line_width(cr, kGridLineWidth);
    set_dash(cr, kSolid);
    set_colour(cr, kGridColour);
    for (double v : L.x_ticks.values) {
        if (v <= f.x0 || v >= f.x1) continue;
        cairo_move_to(cr, f.px(v), f.box.y);
        cairo_line_to(cr, f.px(v), f.box.bottom());
    }
    for (double v : L.y_ticks.values) {
        if (v <= f.y0 || v >= f.y1 || v == 0.0) continue;
        cairo_move_to(cr, f.box.x, f.py(v));
        cairo_line_to(cr, f.box.right(), f.py(v));
    }
    cairo_stroke(cr);
    if (f.y0 < 0.0 && f.y1 > 0.0) {
        set_colour(cr, {0.6, 0.6, 0.6});
        cairo_move_to(cr, f.box.x, f.py(0.0));
        cairo_line_to(cr, f.box.right(), f.py(0.0));
        cairo_stroke(cr);
    }

    // Data, clipped to the axes.
    cairo_save(cr);
    cairo_rectangle(cr, f.box.x, f.box.y, f.box.width, f.box.height);
    cairo_clip(cr);
    if (plot.underlay) {
        cairo_save(cr);
        plot.underlay(cr, f);
        cairo_restore(cr);
    }
    DrawnPlot* drawn = nullptr;
    if (recorder != nullptr) {
        drawn = &recorder->plots_.emplace_back();
        drawn->frame = f;
        drawn->outer = outer;
        drawn->x_ticks = L.x_ticks;
        drawn->y_ticks = L.y_ticks;
        drawn->panel_label = plot.panel_label;
        drawn->x_label = plot.x.label;
        drawn->y_label = plot.y.label;
        TextStyle tick_style;
        tick_style.size = style.tick_label_size;
        drawn->panel_label_bottom = f.box.y - 0.5 * measure_text(cr, "0", tick_style).height - 1.0;  // as draw_axes
        if (L.has_notes) {
            drawn->notes = plot.notes;
            drawn->notes_box = L.notes;
            drawn->notes_padding = kBoxPadding;
            drawn->notes_line_height = measure_lines(cr, plot.notes, style.tick_label_size).line_height;
        }
    }
    for (const Series& s : plot.series) {
        DrawnSeries* line = nullptr;
        if (drawn != nullptr) line = &drawn->series.emplace_back(DrawnSeries{s.label, s.colour, s.dash, {}, {}});
        stroke_series(cr, s, f, line);
    }
    for (double x : plot.x_markers) {
        set_colour(cr, kAxisColour);
        set_dash(cr, kDotted);
        cairo_set_line_width(cr, kAxisLineWidth);
        cairo_move_to(cr, f.px(x), f.box.y);
        cairo_line_to(cr, f.px(x), f.box.bottom());
        cairo_stroke(cr);
        set_dash(cr, kSolid);
    }
    if (plot.overlay) {
        cairo_save(cr);
        plot.overlay(cr, f);
        cairo_restore(cr);
    }
    cairo_restore(cr);

    const std::vector<Rect> exponent_boxes = draw_axes(cr, plot, L, outer, style);
    if (drawn != nullptr) drawn->exponent_boxes = exponent_boxes;
    if (L.has_legend && plot.legend_above) {
        draw_legend(cr, legend_entries(plot.series), L.legend.x, L.legend.y, true, style, false);
    } else if (L.has_legend) {
        draw_box_background(cr, L.legend, true);
        draw_legend(cr, legend_entries(plot.series), L.legend.x, L.legend.y, false, style, false);
    }
    if (L.has_notes) {
        draw_box_background(cr, L.notes, false);
        TextStyle text;
        text.size = style.tick_label_size;
        text.v = VAlign::Top;
        const TextLines lines = measure_lines(cr, plot.notes, style.tick_label_size);
        for (std::size_t i = 0; i < plot.notes.size(); ++i)
            draw_text(cr, plot.notes[i], L.notes.x + kBoxPadding, L.notes.y + kBoxPadding + i * lines.line_height, text);
    }
    cairo_restore(cr);
    return f;
}

}  // namespace equibal::render
