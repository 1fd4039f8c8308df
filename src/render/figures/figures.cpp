#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <limits>
#include <map>
#include <numbers>
#include <optional>

#include "../plot/handles.hpp"
#include "../plot/linkage_parts.hpp"
#include "../plot/numbers.hpp"
#include "../plot/text.hpp"
#include "label_placement.hpp"

namespace equibal::render {

namespace {

using std::string;

// Labels in the paper's notation (Latin Modern, math italic Greek from Latin Modern Math).
const string kDeg(kDegree);
const string kVarphi(greek::kVarphi);
const string kTauSym(greek::kTau);
const string kNuSym(greek::kNu);
const string kPiSym(greek::kPi);
const string kNm = "N" + string(kThinSpace) + "m";
const string kCrankAngleLabel = "Crank angle " + kVarphi + " [" + kDeg + "]";

constexpr double kPanelGap = 8.0;         // between the outer boxes of panels side by side [pt]
constexpr double kLegendRowGap = 3.0;     // below a legend shared by a row of panels [pt]
constexpr double kFigurePadding = 1.0;    // around everything, so no stroke is cut at the page's edge [pt]

// Lengths, nu and their like: three significant digits (numbers.hpp), a power of ten beyond 1e-3 ... 1e6.
string significant(double value) { return significant_markup(value, 3); }

// The change of a peak (from the summary), on two short lines so that the note fits a corner of a narrow
// panel: "peak reduced" / "by 35.20 %", "peak increased" (in bold: balancing made it worse) / "by 12.01 %",
// or "peak unchanged".
std::vector<string> change_note(const SeriesSummary& series) {
    const ChangeWords words = change_words(series.peak_change);
    const string verb = series.peak_change.trend == Trend::Rise ? "<b>" + words.verb + "</b>" : words.verb;
    if (words.amount.empty()) return {"peak " + verb};
    return {"peak " + verb, words.amount};
}

// A measuring context: text metrics do not depend on the surface (hint metrics off, text.hpp).
CairoPtr measuring_context() {
    static thread_local SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
    return CairoPtr(cairo_create(surface.get()));
}

struct DesignLook {
    const DesignSolution* design;
    string label;
    Colour colour;
    Dash dash;
    bool filled;  // its point masses as filled discs (balanced) or open circles (initial)
};

std::vector<DesignLook> designs_of(const Solution& s) {
    return {{&s.initial, "initial", kInitialColour, kInitialDash, false},
            {&s.balanced, "balanced", kBalancedColour, kBalancedDash, true}};
}

Series curve(const std::vector<double>& x, const std::vector<double>& y, const DesignLook& look, bool labelled = true) {
    Series s;
    s.label = labelled ? look.label : "";
    s.x = x;
    s.y = y;
    s.colour = look.colour;
    s.dash = look.dash;
    return s;
}

AxisSpec crank_angle_axis() {
    AxisSpec a;
    a.label = kCrankAngleLabel;
    a.min = 0.0;
    a.max = 360.0;
    a.fixed = true;
    a.step = 90.0;
    return a;
}

std::vector<double> shaking_component(const DesignSolution& d, int component) {
    std::vector<double> values;
    values.reserve(d.shaking.size());
    for (const Screw& s : d.shaking) values.push_back(s(component));
    return values;
}

// ---------------------------------------------------------------------------------------------------------
// Layouts: one panel, a row of panels under a shared legend, a grid of panels.

Figure single_panel(string name, string title, double width, double height, Plot plot, const PlotStyle& style) {
    Figure f{std::move(name), std::move(title), width, height, {}};
    f.draw = [plot = std::move(plot), style, width, height](cairo_t* cr) {
        draw_plot(cr, plot, {kFigurePadding, kFigurePadding, width - 2 * kFigurePadding, height - 2 * kFigurePadding}, style);
    };
    return f;
}

// Panels in `columns` columns, row by row, under one legend (the first panel's series) centred on top; the
// panels of a row share their vertical margins and the panels of a column their horizontal ones, so that
// their axes line up.
Figure panel_grid(string name, string title, double width, double height, std::vector<Plot> plots, int columns,
                  const PlotStyle& style, std::vector<LegendEntry> legend) {
    Figure f{std::move(name), std::move(title), width, height, {}};
    f.draw = [plots = std::move(plots), legend = std::move(legend), columns, style, width, height](cairo_t* cr) {
        double top = kFigurePadding;
        if (!legend.empty()) {
            const Rect size = legend_size(cr, legend, true, style);
            draw_legend(cr, legend, 0.5 * (width - size.width), top, true, style);
            top += size.height + kLegendRowGap;
        }
        const int rows = (static_cast<int>(plots.size()) + columns - 1) / columns;
        const double cell_w = (width - 2 * kFigurePadding - (columns - 1) * kPanelGap) / columns;
        const double cell_h = (height - top - kFigurePadding - (rows - 1) * kPanelGap) / rows;
        auto cell = [&](std::size_t i) {
            const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
            return Rect{kFigurePadding + c * (cell_w + kPanelGap), top + r * (cell_h + kPanelGap), cell_w, cell_h};
        };
        Margins shared{0, 0, 0, 0};
        for (std::size_t i = 0; i < plots.size(); ++i) {
            const Margins m = plot_margins(cr, plots[i], cell(i), style);
            shared.left = std::max(shared.left, m.left);
            shared.right = std::max(shared.right, m.right);
            shared.top = std::max(shared.top, m.top);
            shared.bottom = std::max(shared.bottom, m.bottom);
        }
        for (std::size_t i = 0; i < plots.size(); ++i) draw_plot(cr, plots[i], cell(i), style, shared);
    };
    return f;
}

std::vector<LegendEntry> design_legend(const Solution& s) {
    std::vector<LegendEntry> entries;
    for (const DesignLook& look : designs_of(s)) entries.push_back({look.label, look.colour, look.dash});
    return entries;
}

// The height that gives an equal-scale plot of `plot` at `width` its data's aspect ratio, within limits.
double equal_scale_height(const Plot& plot, double width, const PlotStyle& style, double min_ratio, double max_ratio) {
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (const Series& s : plot.series) {
        for (double v : s.x) x_lo = std::min(x_lo, v), x_hi = std::max(x_hi, v);
        for (double v : s.y) y_lo = std::min(y_lo, v), y_hi = std::max(y_hi, v);
    }
    const double inner = width - 2 * kFigurePadding;
    if (!(x_hi > x_lo) || !(y_hi > y_lo)) return width * max_ratio;
    const CairoPtr cr = measuring_context();
    const Margins m = plot_margins(cr.get(), plot, {0, 0, inner, inner}, style);
    const double box_w = inner - m.left - m.right;
    const double box_h = box_w * (y_hi - y_lo) / (x_hi - x_lo);
    return std::clamp(box_h + m.top + m.bottom + 2 * kFigurePadding, min_ratio * width, max_ratio * width);
}

double single_width(const SizePreset& p) { return mm(p.single_column_mm); }
double double_width(const SizePreset& p) { return mm(p.double_column_mm); }

// ---------------------------------------------------------------------------------------------------------
// Fig. 3

struct Fig3Component {
    const char* stem;
    const char* title;
    string axis_label;
};

const std::array<Fig3Component, 3>& fig3_components() {
    static const std::array<Fig3Component, 3> components = {{
        {"fig3a_torque", "Shaking torque", "Shaking torque " + kTauSym + "_{sh} [" + kNm + "]"},
        {"fig3b_force_x", "Shaking force, x component", "Shaking force <i>F</i>_{sh,<i>x</i>} [N]"},
        {"fig3c_force_y", "Shaking force, y component", "Shaking force <i>F</i>_{sh,<i>y</i>} [N]"},
    }};
    return components;
}

const SeriesSummary& shaking_summary(const Solution& s, int component) {
    return component == 0 ? s.summary.torque : component == 1 ? s.summary.force_x : s.summary.force_y;
}

// ---------------------------------------------------------------------------------------------------------
// The linkage in data coordinates (mechanism.*, centre_of_mass.*)

int pose_index(const Solution& s, double pose_deg) {
    int best = 0;
    for (std::size_t j = 0; j < s.crank_angle_deg.size(); ++j)
        if (std::abs(s.crank_angle_deg[j] - pose_deg) < std::abs(s.crank_angle_deg[best] - pose_deg)) best = static_cast<int>(j);
    return best;
}

// The linkage at one state, from the description alone: its points, its links as bars between two joints,
// a plate for each link with three or more, a block on every slide, the guides fixed to the ground, a slot
// for each guide in a moving link, and the circle the driven link's moving joint runs on. No joint or link
// is known by name.
struct Pose {
    struct Joint {
        string name;
        Vector2d at;
        bool pivot;  // a ground pivot (Solution::is_ground_pivot), drawn on a triangle
    };
    struct Bar {
        int a, b;       // indices into joints
        string symbol;  // the length's symbol, "l_1"
    };
    struct Block {
        int joint;
        Vector2d direction;  // the guide's, unit
    };
    struct Guide {
        Vector2d point, direction;
        int offset_from = -1;  // the fixed joint its offset is measured from, or -1
        string offset_symbol;
        int block = -1;  // index into blocks: the one on this guide, whose underside is the guide's surface
    };
    struct Slot {
        Vector2d from, to;  // its centre line: the stretch of the carrier's line the block runs over [m]
        int block = -1;     // index into blocks: the slot is as wide as its block
    };
    // A disc drawn over the linkage (a point mass): a block under one grows to hold it (block_size).
    struct Disc {
        Vector2d at;  // [m]
        double radius;  // [pt], its stroke included
    };
    std::vector<Joint> joints;
    std::vector<Bar> bars;
    std::vector<std::vector<Vector2d>> plates;  // each a convex outline, counter-clockwise
    std::vector<Block> blocks;
    std::vector<Guide> guides;  // fixed to the ground
    std::vector<Slot> slots;
    std::vector<Disc> discs;
    int driven_pivot = -1;    // the fixed joint the driven link turns about
    double driven_length = 0;  // [m]: the radius of its moving joint's circle, and the scale of the small parts
};

Pose pose_of(const Solution& s, int j) {
    Pose p;
    auto joint_index = [&](const string& name) { return s.point_index(name); };
    for (const NamedPoint& q : s.points) p.joints.push_back({q.name, q.positions[static_cast<std::size_t>(j)], s.is_ground_pivot(q)});
    for (const Link& l : s.links)
        if (l.joints.size() == 2) p.bars.push_back({joint_index(l.joints[0]), joint_index(l.joints[1]), l.length_symbol});
    const std::vector<Vector2d> at = pose_at_state(s, static_cast<std::size_t>(j));
    for (const Plate& plate : plates_at(s, at)) p.plates.push_back(plate.outline);
    for (const Guide& g : s.guides) {
        const GuideLine line = guide_line(s, g, at);
        const Link& on = s.links[static_cast<std::size_t>(s.link_index(g.link))];
        p.blocks.push_back({joint_index(on.joints.at(0)), line.direction});
        if (g.fixed()) {
            p.guides.push_back({line.point, line.direction, g.offset_from.empty() ? -1 : joint_index(g.offset_from),
                                g.offset_symbol, static_cast<int>(p.blocks.size()) - 1});
        } else {
            const SlotRange range = slot_range(s, g);
            p.slots.push_back({line.point + range.lo * line.direction, line.point + range.hi * line.direction,
                               static_cast<int>(p.blocks.size()) - 1});
        }
    }
    for (const JointInfo& m : s.joints) {
        if (m.kind != "motor") continue;
        const Link& driven = s.links[static_cast<std::size_t>(s.link_index(m.to))];
        for (const string& name : driven.joints)
            if (s.point(name).fixed) p.driven_pivot = joint_index(name);
        p.driven_length = driven.length;
    }
    if (p.driven_length <= 0.0)
        for (const Link& l : s.links) p.driven_length = std::max(p.driven_length, l.length);
    return p;
}

const Vector2d& pivot_of(const Pose& p) { return p.joints[static_cast<std::size_t>(std::max(p.driven_pivot, 0))].at; }

// The room between a disc on a block and the block's outline [pt]: the outline's half width and a gap.
constexpr double kBlockClearance = 0.5 * kAxisLineWidth + 0.6;

// A block's length along its line and its height across it [m]: 0.22 l by 0.12 l (l the driven link's length),
// grown in proportion where a disc's centre falls on it, until every such disc lies inside it clear of its
// outline (a heavy block's own mass, say, or a vertex on it), so that no point mass hides a block.
Vector2d block_size(const Pose& p, const Pose::Block& b, const Frame& f) {
    const Vector2d nominal(0.22 * p.driven_length, 0.12 * p.driven_length);
    const Vector2d& at = p.joints[static_cast<std::size_t>(b.joint)].at;
    double grow = 1.0;
    for (bool grew = true; grew;) {  // a grown block can reach another disc; each round takes in at least one
        grew = false;
        const Vector2d half = 0.5 * grow * nominal;
        for (const Pose::Disc& d : p.discs) {
            const double along = std::abs(b.direction.dot(d.at - at)), across = std::abs(cross(b.direction, d.at - at));
            if (along > half.x() || across > half.y()) continue;
            const double room = (d.radius + kBlockClearance) / f.scale_x();  // [m]
            const double needed = std::max((along + room) / (0.5 * nominal.x()), (across + room) / (0.5 * nominal.y()));
            if (needed > grow * (1.0 + 1e-12)) grow = needed, grew = true;
        }
    }
    return grow * nominal;
}

// The side of a fixed guide its surface is drawn on (unit, normal to the guide): away from the driven link's
// pivot, below the line when the pivot is on it.
Vector2d surface_side(const Pose& p, const Pose::Guide& g) {
    const Vector2d n = rotate90(g.direction);
    const double side_of_pivot = n.dot(pivot_of(p) - g.point), l = p.driven_length;
    return side_of_pivot > 1e-12 * l || (std::abs(side_of_pivot) <= 1e-12 * l && n.y() > 0) ? Vector2d(-n) : n;
}

void line(cairo_t* cr, const Frame& f, const Vector2d& a, const Vector2d& b) {
    cairo_move_to(cr, f.px(a.x()), f.py(a.y()));
    cairo_line_to(cr, f.px(b.x()), f.py(b.y()));
}

// Each guide across the axes with hatching under it, the driven link's circle, the links, the blocks on the
// guides and the joints, in grey: the stage on which the data is drawn.
void draw_linkage(cairo_t* cr, const Frame& f, const Pose& p) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    set_dash(cr, kSolid);
    const double l = p.driven_length;
    const Vector2d pivot = pivot_of(p);
    for (const Pose::Guide& g : p.guides) {
        // A line through the axes along u, with short hatches on its surface.
        const Vector2d& u = g.direction;
        const Vector2d n = surface_side(p, g);
        const double reach = 4.0 * (std::abs(f.x1 - f.x0) + std::abs(f.y1 - f.y0));
        const double block_height = block_size(p, p.blocks[static_cast<std::size_t>(g.block)], f).y();
        const Vector2d base = g.point + n * (0.5 * block_height);  // the guide's surface, under the block
        set_colour(cr, kLinkageColour);
        cairo_set_line_width(cr, kAxisLineWidth);
        line(cr, f, base - reach * u, base + reach * u);
        cairo_stroke(cr);
        const double hatch = 5.0 / f.scale_x();  // 5 pt apart
        const double t0 = u.dot(Vector2d(f.x0, f.y0) - base), t1 = u.dot(Vector2d(f.x1, f.y1) - base);
        cairo_set_line_width(cr, 0.4);
        for (double t = std::floor(std::min(t0, t1) / hatch) * hatch - hatch; t <= std::max(t0, t1) + hatch; t += hatch) {
            const Vector2d a = base + t * u;
            line(cr, f, a, a + (0.6 * hatch) * (n - u));
        }
        cairo_stroke(cr);
    }

    // The driven link's circle, faint: where its moving joint goes over a turn.
    if (p.driven_pivot >= 0) {
        cairo_set_line_width(cr, kGridLineWidth);
        set_dash(cr, kDotted);
        cairo_new_sub_path(cr);
        cairo_arc(cr, f.px(pivot.x()), f.py(pivot.y()), l * f.scale_x(), 0, 2 * std::numbers::pi);
        cairo_stroke(cr);
        set_dash(cr, kSolid);
    }

    // Plates under the bars: a light fill, edged as a bar is drawn.
    for (const std::vector<Vector2d>& outline : p.plates) {
        cairo_move_to(cr, f.px(outline[0].x()), f.py(outline[0].y()));
        for (std::size_t k = 1; k < outline.size(); ++k) cairo_line_to(cr, f.px(outline[k].x()), f.py(outline[k].y()));
        cairo_close_path(cr);
        set_colour(cr, kPlateColour);
        cairo_fill_preserve(cr);
        set_colour(cr, kBarColour);
        cairo_set_line_width(cr, kLinkLineWidth * 1.6);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_stroke(cr);
    }
    // Links, then the slots cut in them, then the blocks, then the joints on top.
    set_colour(cr, kBarColour);
    cairo_set_line_width(cr, kLinkLineWidth * 1.6);
    for (const Pose::Bar& b : p.bars) line(cr, f, p.joints[static_cast<std::size_t>(b.a)].at, p.joints[static_cast<std::size_t>(b.b)].at);
    cairo_stroke(cr);
    for (const Pose::Slot& slot : p.slots) {
        // A rectangle as wide as the block, from end to end of the block's travel plus half a block each way.
        const Vector2d u = (slot.to - slot.from).norm() > 0 ? Vector2d((slot.to - slot.from).normalized()) : Vector2d(1, 0);
        const Vector2d block = block_size(p, p.blocks[static_cast<std::size_t>(slot.block)], f);
        const Vector2d half_width = rotate90(u) * (0.5 * block.y()), past = u * (0.5 * block.x());
        const Vector2d corners[4] = {slot.from - past - half_width, slot.to + past - half_width,
                                     slot.to + past + half_width, slot.from - past + half_width};
        cairo_move_to(cr, f.px(corners[0].x()), f.py(corners[0].y()));
        for (int k = 1; k < 4; ++k) cairo_line_to(cr, f.px(corners[k].x()), f.py(corners[k].y()));
        cairo_close_path(cr);
        set_colour(cr, kBackgroundColour);
        cairo_fill_preserve(cr);
        set_colour(cr, kLinkageColour);
        cairo_set_line_width(cr, kAxisLineWidth);
        cairo_stroke(cr);
    }
    for (const Pose::Block& b : p.blocks) {
        const Vector2d& at = p.joints[static_cast<std::size_t>(b.joint)].at;
        const Vector2d size = block_size(p, b, f) * f.scale_x();  // [pt]
        cairo_save(cr);
        cairo_translate(cr, f.px(at.x()), f.py(at.y()));
        cairo_rotate(cr, -std::atan2(b.direction.y(), b.direction.x()));
        cairo_rectangle(cr, -0.5 * size.x(), -0.5 * size.y(), size.x(), size.y());
        cairo_restore(cr);
        set_colour(cr, {0.9, 0.9, 0.9});
        cairo_fill_preserve(cr);
        set_colour(cr, kLinkageColour);
        cairo_set_line_width(cr, kAxisLineWidth);
        cairo_stroke(cr);
    }

    // Every ground pivot on a small triangle; every point a ring.
    for (const Pose::Joint& q : p.joints) {
        if (!q.pivot) continue;
        const double ox = f.px(q.at.x()), oy = f.py(q.at.y());
        cairo_move_to(cr, ox, oy);
        cairo_line_to(cr, ox + 4.0, oy + 7.0);
        cairo_line_to(cr, ox - 4.0, oy + 7.0);
        cairo_close_path(cr);
        set_colour(cr, {0.9, 0.9, 0.9});
        cairo_fill_preserve(cr);
        set_colour(cr, kLinkageColour);
        cairo_set_line_width(cr, kAxisLineWidth);
        cairo_stroke(cr);
    }
    for (const Pose::Joint& q : p.joints) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, f.px(q.at.x()), f.py(q.at.y()), 1.6, 0, 2 * std::numbers::pi);
        set_colour(cr, kBackgroundColour);
        cairo_fill_preserve(cr);
        set_colour(cr, kLinkageColour);
        cairo_set_line_width(cr, 0.6);
        cairo_stroke(cr);
    }
}


// Labels of the joints: a joint on a block above the block; any other above it, on the side of the page
// away from its links (left when its links run to the right), clear of its ring and of a ground triangle.
void label_joints(cairo_t* cr, const Frame& f, const Pose& p, const PlotStyle& style) {
    TextStyle text;
    text.size = style.tick_label_size;
    text.colour = kLinkageColour;
    for (std::size_t k = 0; k < p.joints.size(); ++k) {
        const Pose::Joint& q = p.joints[k];
        const double x = f.px(q.at.x()), y = f.py(q.at.y());
        const string label = name_markup(q.name, true);
        const auto block = std::find_if(p.blocks.begin(), p.blocks.end(), [k](const Pose::Block& b) { return b.joint == static_cast<int>(k); });
        if (block != p.blocks.end()) {
            // Above the block, or under it where its guide's surface lies above (a ram under its guide).
            const auto guide = std::find_if(p.guides.begin(), p.guides.end(), [&](const Pose::Guide& g) {
                return g.block == static_cast<int>(block - p.blocks.begin());
            });
            const bool under = guide != p.guides.end() && surface_side(p, *guide).y() > 0.0;
            const double clear = 0.5 * block_size(p, *block, f).y() * f.scale_x() + 1.5;
            text.h = HAlign::Centre;
            text.v = under ? VAlign::Top : VAlign::Bottom;
            draw_text(cr, label, x, under ? y + clear : y - clear, text);
            continue;
        }
        double reach_right = 0.0;  // how far its links run to the right of it on the page
        for (const Pose::Bar& b : p.bars) {
            if (b.a != static_cast<int>(k) && b.b != static_cast<int>(k)) continue;
            const Vector2d& other = p.joints[static_cast<std::size_t>(b.a == static_cast<int>(k) ? b.b : b.a)].at;
            reach_right += f.px(other.x()) - x;
        }
        text.h = reach_right >= 0.0 ? HAlign::Right : HAlign::Left;
        text.v = VAlign::Bottom;
        const double dx = q.pivot ? 3.0 : 2.5, dy = q.pivot ? 1.5 : 2.0;
        draw_text(cr, label, reach_right >= 0.0 ? x - dx : x + dx, y - dy, text);
    }
}

void arrowhead(cairo_t* cr, double x, double y, double dx, double dy, double size) {
    const double length = std::hypot(dx, dy);
    if (length == 0.0) return;
    dx /= length, dy /= length;
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x - size * dx + 0.35 * size * dy, y - size * dy - 0.35 * size * dx);
    cairo_line_to(cr, x - size * dx - 0.35 * size * dy, y - size * dy + 0.35 * size * dx);
    cairo_close_path(cr);
    cairo_fill(cr);
}

// A dimension between a and b: a line `offset` pt to the left of a->b with arrows, extension lines, and
// `label` beside its middle.
void dimension(cairo_t* cr, const Frame& f, const Vector2d& a, const Vector2d& b, double offset, const string& label,
               const PlotStyle& style) {
    const double ax = f.px(a.x()), ay = f.py(a.y()), bx = f.px(b.x()), by = f.py(b.y());
    const double dx = bx - ax, dy = by - ay, length = std::hypot(dx, dy);
    if (length < 1.0) return;
    const double nx = dy / length, ny = -dx / length;  // the left normal on the page
    const double a1x = ax + offset * nx, a1y = ay + offset * ny, b1x = bx + offset * nx, b1y = by + offset * ny;
    set_colour(cr, kTextColour);
    set_dash(cr, kSolid);
    cairo_set_line_width(cr, 0.35);
    const double over = offset > 0 ? 1.5 : -1.5;
    cairo_move_to(cr, ax + 1.5 * nx * (offset > 0 ? 1 : -1), ay + 1.5 * ny * (offset > 0 ? 1 : -1));
    cairo_line_to(cr, a1x + over * nx, a1y + over * ny);
    cairo_move_to(cr, bx + 1.5 * nx * (offset > 0 ? 1 : -1), by + 1.5 * ny * (offset > 0 ? 1 : -1));
    cairo_line_to(cr, b1x + over * nx, b1y + over * ny);
    cairo_move_to(cr, a1x, a1y);
    cairo_line_to(cr, b1x, b1y);
    cairo_stroke(cr);
    arrowhead(cr, a1x, a1y, -dx, -dy, 3.0);
    arrowhead(cr, b1x, b1y, dx, dy, 3.0);
    TextStyle text;
    text.size = style.tick_label_size;
    text.h = HAlign::Centre;
    text.v = VAlign::Middle;
    const TextBox box = measure_text(cr, label, text);
    // Beside the line's middle, on the side away from the link, clear of the line by the label's half size.
    const double side = offset > 0 ? 1.0 : -1.0;
    const double clearance = 2.0 + 0.5 * std::abs(box.width * nx) + 0.5 * std::abs(box.height * ny);
    const double mx = 0.5 * (a1x + b1x) + side * clearance * nx, my = 0.5 * (a1y + b1y) + side * clearance * ny;
    text.v = VAlign::Top;
    draw_text(cr, label, mx, my - 0.5 * box.height, text);
}

// Points along what draw_linkage draws, for the legend and notes to keep clear of.
std::vector<std::pair<double, double>> linkage_points(const Pose& p) {
    std::vector<std::pair<double, double>> points;
    auto along = [&](const Vector2d& a, const Vector2d& b) {
        for (int k = 0; k <= 20; ++k) {
            const Vector2d q = a + (b - a) * (k / 20.0);
            points.emplace_back(q.x(), q.y());
        }
    };
    for (const Pose::Bar& b : p.bars) along(p.joints[static_cast<std::size_t>(b.a)].at, p.joints[static_cast<std::size_t>(b.b)].at);
    for (const std::vector<Vector2d>& outline : p.plates)
        for (std::size_t k = 0; k < outline.size(); ++k) along(outline[k], outline[(k + 1) % outline.size()]);
    for (const Pose::Slot& slot : p.slots) along(slot.from, slot.to);
    const double l = p.driven_length;
    if (p.driven_pivot >= 0)
        for (int k = 0; k < 72; ++k) {
            const double a = k * std::numbers::pi / 36;
            points.emplace_back(pivot_of(p).x() + l * std::cos(a), pivot_of(p).y() + l * std::sin(a));
        }
    for (const Pose::Block& b : p.blocks) {
        const Vector2d& at = p.joints[static_cast<std::size_t>(b.joint)].at;
        const Vector2d& u = b.direction;
        const Vector2d n = rotate90(u) * (0.08 * l);
        along(at - 0.12 * l * u - n, at + 0.12 * l * u + n);
        along(at - 0.12 * l * u + n, at + 0.12 * l * u - n);
    }
    return points;
}

// A short label at the middle of a link, on its left (page) side, on a white box so that lines under it
// do not hide it.
void label_link(cairo_t* cr, const Frame& f, const Vector2d& a, const Vector2d& b, const string& label,
                const PlotStyle& style) {
    const double ax = f.px(a.x()), ay = f.py(a.y()), bx = f.px(b.x()), by = f.py(b.y());
    const double length = std::hypot(bx - ax, by - ay);
    if (length < 1.0) return;
    double nx = (by - ay) / length, ny = -(bx - ax) / length;
    if (ny > 0) nx = -nx, ny = -ny;  // the side facing up the page
    TextStyle text;
    text.size = style.tick_label_size;
    text.h = HAlign::Centre;
    text.v = VAlign::Top;
    const TextBox box = measure_text(cr, label, text);
    const double clearance = 3.5 + 0.5 * std::abs(box.width * nx) + 0.5 * std::abs(box.height * ny);
    const double mx = 0.5 * (ax + bx) + clearance * nx, my = 0.5 * (ay + by) + clearance * ny - 0.5 * box.height;
    cairo_rectangle(cr, mx + box.left - 0.8, my - 0.3, box.width + 1.6, box.height + 0.6);
    set_colour(cr, kBackgroundColour);
    cairo_fill(cr);
    draw_text(cr, label, mx, my, text);
}

struct LinkCentre {
    Vector2d position;
    double mass;
};

// Each designed link's centre of mass at state j: the mean of its point masses (equal masses, Sec. 2).
std::vector<LinkCentre> link_centres(const DesignSolution& d, int links, int j) {
    std::vector<LinkCentre> centres;
    for (int l = 0; l < links; ++l) {
        Vector2d sum = Vector2d::Zero();
        double mass = 0.0;
        int count = 0;
        for (const PointMassTrack& t : d.point_masses)
            if (t.link == l) sum += t.mass * t.positions[j], mass += t.mass, ++count;
        if (count >= 3) centres.push_back({sum / mass, mass});  // a designed link (three masses)
    }
    return centres;
}

// An invisible series that makes the automatic range reach the given points.
Series extent(const std::vector<Vector2d>& points) {
    Series s;
    s.line_width = 0.0;
    for (const Vector2d& p : points) s.x.push_back(p.x()), s.y.push_back(p.y());
    return s;
}

Series legend_only(const DesignLook& look, Marker marker, const string& label) {
    Series s;
    s.label = label;
    s.colour = look.colour;
    s.dash = look.dash;
    s.marker = marker;
    s.marker_filled = look.filled;
    return s;
}

}  // namespace

PlotStyle plot_style(const SizePreset& preset) { return {preset.label_size, preset.tick_label_size}; }

const SizePreset* find_preset(std::string_view name) {
    for (const SizePreset& p : kSizePresets)
        if (p.name == name) return &p;
    return nullptr;
}

Plot fig3_panel(const Solution& s, int component) {
    const Fig3Component& c = fig3_components()[static_cast<std::size_t>(component)];
    Plot plot;
    plot.x = crank_angle_axis();
    plot.y.label = c.axis_label;
    plot.y.any_magnitude = true;
    for (const DesignLook& look : designs_of(s))
        plot.series.push_back(curve(s.crank_angle_deg, shaking_component(*look.design, component), look));
    plot.notes = change_note(shaking_summary(s, component));
    return plot;
}

Figure fig3_figure(const Solution& s, const SizePreset& preset) {
    std::vector<Plot> panels;
    for (int k = 0; k < 3; ++k) {
        Plot p = fig3_panel(s, k);
        p.legend = false;
        p.panel_label = string("(") + static_cast<char>('a' + k) + ")";
        panels.push_back(std::move(p));
    }
    const double wide = double_width(preset);
    return panel_grid("fig3", "Fig. 3: shaking torque and shaking force, initial and balanced", wide,
                      preset.row_aspect * wide, std::move(panels), 3, plot_style(preset), design_legend(s));
}

namespace {

// What every figure's builder shares: the preset, its style and the sizes it sets.
struct Layout {
    const FigureOptions& options;
    PlotStyle style;
    double wide, narrow, row_height, panel_height;
};

// The pose the linkage figures draw: the state nearest the options' crank angle.
struct PoseAt {
    int j;
    Pose pose;
    int links;
    string note;  // "phi = 60 deg"
};
PoseAt pose_at(const Solution& s, const FigureOptions& options) {
    const int j = pose_index(s, options.pose_deg);
    return {j, pose_of(s, j), static_cast<int>(s.links.size()),
            kVarphi + " = " + fixed(s.crank_angle_deg[static_cast<std::size_t>(j)], 0) + kDeg};
}

// Fig. 3: three panels in a row under one legend, and each panel alone for subfigures.
std::vector<Figure> fig3_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    std::vector<Figure> figures;
    figures.push_back(fig3_figure(s, options.preset));
    for (int k = 0; k < 3; ++k) {
        const Fig3Component& c = fig3_components()[static_cast<std::size_t>(k)];
        figures.push_back(single_panel(c.stem, string("Fig. 3 (") + static_cast<char>('a' + k) + "): " + c.title,
                                       narrow, panel_height, fig3_panel(s, k), style));
    }
    return figures;
}

// The motor's driving torque.
std::vector<Figure> motor_torque_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    std::vector<Figure> figures;
    Plot p;
    p.x = crank_angle_axis();
    p.y.label = "Motor torque " + kTauSym + "_{m} [" + kNm + "]";
    p.y.any_magnitude = true;
    for (const DesignLook& look : designs_of(s)) p.series.push_back(curve(s.crank_angle_deg, look.design->motor_torque, look));
    p.notes = change_note(s.summary.motor_torque);
    figures.push_back(single_panel("motor_torque", "Driving torque of the motor, initial and balanced", narrow,
                                   panel_height, std::move(p), style));
    return figures;
}

// The shaking force's locus over a turn, equal scales; a marker where the turn starts, an arrow for
// its sense.
std::vector<Figure> shaking_force_polar_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    std::vector<Figure> figures;
    Plot p;
    p.x.label = "Shaking force <i>F</i>_{sh,<i>x</i>} [N]";
    p.y.label = "Shaking force <i>F</i>_{sh,<i>y</i>} [N]";
    p.x.any_magnitude = p.y.any_magnitude = true;
    p.equal_scale = true;
    for (const DesignLook& look : designs_of(s)) {
        Series c = curve(shaking_component(*look.design, 1), shaking_component(*look.design, 2), look);
        c.marker = Marker::Circle;
        c.marker_filled = look.filled;
        c.marker_size = 3.0;
        c.marker_at = {0};
        p.series.push_back(std::move(c));
    }
    p.notes = {"markers: " + kVarphi + " = 0" + kDeg};
    const auto series = p.series;
    p.overlay = [series](cairo_t* cr, const Frame& f) {
        for (const Series& c : series) {
            const std::size_t n = c.x.size();
            if (n < 8) continue;
            const std::size_t i = n / 8;  // an eighth of a turn on
            set_colour(cr, c.colour);
            arrowhead(cr, f.px(c.x[i]), f.py(c.y[i]), f.px(c.x[i + 1]) - f.px(c.x[i - 1]), f.py(c.y[i + 1]) - f.py(c.y[i - 1]), 4.0);
        }
    };
    const double height = equal_scale_height(p, narrow, style, 0.45, 1.0);
    figures.push_back(single_panel("shaking_force_polar", "Locus of the shaking force over one turn", narrow, height,
                                   std::move(p), style));
    return figures;
}

// The whole mechanism's centre of mass over a turn, over the linkage at one pose.
std::vector<Figure> centre_of_mass_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    const auto [j, pose, links, pose_note] = pose_at(s, options);
    std::vector<Figure> figures;
    Plot p;
    p.x.label = "<i>x</i> [m]";
    p.y.label = "<i>y</i> [m]";
    p.equal_scale = true;
    for (const DesignLook& look : designs_of(s)) {
        Series c;
        c.label = look.label;
        c.colour = look.colour;
        c.dash = look.dash;
        for (const Vector2d& g : look.design->centre_of_mass) c.x.push_back(g.x()), c.y.push_back(g.y());
        c.marker = Marker::CentreOfMass;
        c.marker_size = 4.5;
        c.marker_at = {j};
        p.series.push_back(std::move(c));
    }
    // The driven link's circle and room for a block beside every joint.
    const double l1 = pose.driven_length;
    std::vector<Vector2d> reach = {pivot_of(pose) + Vector2d(-l1, -l1), pivot_of(pose) + Vector2d(l1, l1)};
    for (const Pose::Joint& q : pose.joints) reach.push_back(q.at + Vector2d(0.15 * l1, 0)), reach.push_back(q.at - Vector2d(0.15 * l1, 0));
    p.series.push_back(extent(reach));
    p.notes = {"linkage at " + pose_note};
    p.keep_clear = linkage_points(pose);
    p.underlay = [pose](cairo_t* cr, const Frame& f) { draw_linkage(cr, f, pose); };
    p.overlay = [pose, style](cairo_t* cr, const Frame& f) { label_joints(cr, f, pose, style); };
    const double height = equal_scale_height(p, narrow, style, 0.45, 1.0);
    figures.push_back(single_panel("centre_of_mass", "Locus of the mechanism's centre of mass, initial and balanced",
                                   narrow, height, std::move(p), style));
    return figures;
}

// The load in each joint that carries a force: O, B, C and the slide.
std::vector<Figure> joint_loads_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    std::vector<Figure> figures;
    std::vector<Plot> panels;
    char letter = 'a';
    for (std::size_t k = 0; k < s.joints.size(); ++k) {
        const JointInfo& joint = s.joints[k];
        if (joint.kind == "motor") continue;
        Plot p;
        p.x = crank_angle_axis();
        const string where = (joint.kind == "prismatic" ? "slide " : "joint ") + name_markup(joint.name);
        p.y.label = "Load at " + where + " [N]";
        p.y.any_magnitude = true;
        p.y.include_zero = true;
        for (const DesignLook& look : designs_of(s))
            p.series.push_back(curve(s.crank_angle_deg, look.design->joint_loads[k].force_magnitude, look, false));
        p.panel_label = string("(") + letter++ + ") " + name_markup(joint.from) + "\u2013" + name_markup(joint.to);
        p.notes = change_note(s.summary.joints[k]);
        p.legend = false;
        panels.push_back(std::move(p));
    }
    // Two columns; two rows fill the height the presets' four joints have always had, and each further row
    // adds as much again, so that a six-bar's panels keep the presets' proportions.
    const int rows = std::max(2, static_cast<int>((panels.size() + 1) / 2));
    const double height = 1.65 * options.preset.row_aspect * wide * rows / 2.0;
    figures.push_back(panel_grid("joint_loads", "Magnitude of the joint loads, initial and balanced", wide, height,
                                 std::move(panels), 2, style, design_legend(s)));
    return figures;
}

// The dimensionless coefficients of Sec. 3.1: Pi4 and Pi5 of both designs, and every kinematic group (the
// same for both designs): (c) the velocity groups, each link's angular velocity over omega and each block's
// velocity along its line over x omega, (d) the acceleration groups likewise. A link has one colour and dash
// in both panels, named in the legend with the Pi1..Pi3 it carries (a block that also turns, twice: its
// turning and its sliding).
std::vector<Figure> coefficients_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    std::vector<Figure> figures;
    std::vector<Plot> panels;
    for (int which : {4, 5}) {
        Plot p;
        p.x = crank_angle_axis();
        p.y.label = kPiSym + "_{" + std::to_string(which) + "} " +
                    (which == 4 ? "(force coefficient)" : "(torque coefficient)");
        for (const DesignLook& look : designs_of(s)) {
            std::vector<double> values;
            for (const DimensionlessState& c : look.design->coefficients) values.push_back(which == 4 ? c.Pi4 : c.Pi5);
            p.series.push_back(curve(s.crank_angle_deg, values, look, false));
        }
        p.legend = false;
        panels.push_back(std::move(p));
    }
    // The legend's name of a group's curve: its link's, and how it moves when the link both turns and slides.
    auto curve_name = [&](const KinematicGroup& g) {
        const bool both = std::any_of(s.kinematic_groups.begin(), s.kinematic_groups.end(),
                                      [&](const KinematicGroup& o) { return o.link == g.link && o.angular() != g.angular(); });
        return both ? g.link + (g.angular() ? " (turning)" : " (sliding)") : g.link;
    };
    std::vector<string> names;
    for (const KinematicGroup& g : s.kinematic_groups)
        if (std::find(names.begin(), names.end(), curve_name(g)) == names.end()) names.push_back(curve_name(g));
    // The legend's label: the name and the coefficients' Pi1..Pi3 among its curves, "slider (Pi1, Pi2)".
    auto label_of = [&](const string& name) {
        string pis;
        for (const KinematicGroup& g : s.kinematic_groups)
            if (curve_name(g) == name && !g.paper.empty()) pis += (pis.empty() ? "" : ", ") + kPiSym + "_{" + g.paper.substr(2) + "}";
        return pis.empty() ? name : name + " (" + pis + ")";
    };
    const string omega(greek::kOmega);
    std::vector<LegendEntry> legend = design_legend(s);
    // The axes name the kinds of group there are: the links' turning, the blocks' sliding, or both.
    const bool turning = std::any_of(s.kinematic_groups.begin(), s.kinematic_groups.end(), [](const KinematicGroup& g) { return g.angular(); });
    const bool sliding = std::any_of(s.kinematic_groups.begin(), s.kinematic_groups.end(), [](const KinematicGroup& g) { return !g.angular(); });
    for (bool acceleration : {false, true}) {
        Plot p;
        p.x = crank_angle_axis();
        const string turning_label = acceleration ? string(greek::kAlpha) + "_{<i>i</i>}/" + omega + "^{2}" : omega + "_{<i>i</i>}/" + omega;
        const string sliding_label = acceleration ? "<i>a</i>/(<i>x</i>" + omega + "^{2})" : "<i>v</i>/(<i>x</i>" + omega + ")";
        p.y.label = turning && sliding ? turning_label + " and " + sliding_label
                    : sliding          ? sliding_label
                    : turning          ? turning_label
                                       : string(acceleration ? "Acceleration groups (none)" : "Velocity groups (none)");
        for (const KinematicGroup& g : s.kinematic_groups) {
            if (g.acceleration() != acceleration) continue;
            const auto k = static_cast<std::size_t>(std::find(names.begin(), names.end(), curve_name(g)) - names.begin());
            Series c;
            c.label = label_of(curve_name(g));
            c.x = s.crank_angle_deg;
            c.y = g.values;
            c.colour = kSeriesColours[k % kSeriesColours.size()];
            c.dash = kSeriesDashes[k % kSeriesDashes.size()];
            p.series.push_back(std::move(c));
        }
        // The curves fill the panel: their legend joins the designs' in the row above the panels.
        p.legend = false;
        if (!acceleration)
            for (const LegendEntry& e : legend_entries(p.series)) legend.push_back(e);
        panels.push_back(std::move(p));
    }
    for (std::size_t k = 0; k < panels.size(); ++k) panels[k].panel_label = string("(") + static_cast<char>('a' + k) + ")";
    figures.push_back(panel_grid("coefficients", "Dimensionless coefficients over the cycle", wide, row_height,
                                 std::move(panels), 4, style, std::move(legend)));
    return figures;
}

// The linkage at one pose with both designs' point masses (discs of area proportional to mass), their
// triangles, the links' centres of mass, and the dimensions l1, l2 and the offset.
std::vector<Figure> mechanism_figures(const Solution& s, const Layout& layout) {
    const auto& [options, style, wide, narrow, row_height, panel_height] = layout;
    const auto [j, bare_pose, links, pose_note] = pose_at(s, options);
    Pose pose = bare_pose;
    std::vector<Figure> figures;
    Plot p;
    p.x.label = "<i>x</i> [m]";
    p.y.label = "<i>y</i> [m]";
    p.equal_scale = true;
    std::vector<Vector2d> points;
    for (const Pose::Joint& q : pose.joints) points.push_back(q.at);
    double heaviest = 0.0;
    for (const DesignLook& look : designs_of(s))
        for (const PointMassTrack& t : look.design->point_masses) {
            points.push_back(t.positions[static_cast<std::size_t>(j)]);
            heaviest = std::max(heaviest, t.mass);
        }
    // The heaviest 6 pt across, whatever the unit of mass (masses are > 0, a massless slider's disc is a dot).
    const double radius_per_sqrt_mass = heaviest > 0.0 ? 3.0 / std::sqrt(heaviest) : 0.0;
    constexpr double kDiscLineWidth = 0.7;
    for (const DesignLook& look : designs_of(s))
        for (const PointMassTrack& t : look.design->point_masses)
            pose.discs.push_back({t.positions[static_cast<std::size_t>(j)],
                                  radius_per_sqrt_mass * std::sqrt(t.mass) + 0.5 * kDiscLineWidth});
    const double l1 = pose.driven_length;
    std::vector<Vector2d> padded;
    for (const Vector2d& q : points)
        for (const Vector2d& d : {Vector2d(0.12 * l1, 0.12 * l1), Vector2d(-0.12 * l1, -0.12 * l1)}) padded.push_back(q + d);
    p.series.push_back(extent(padded));
    for (const DesignLook& look : designs_of(s)) {
        Series legend = legend_only(look, Marker::Circle, look.label);
        legend.line_width = kDataLineWidth;
        p.series.push_back(legend);
    }
    const DesignLook com_look{nullptr, "", kLinkageColour, kSolid, true};
    Series com = legend_only(com_look, Marker::CentreOfMass, "centre of mass");
    com.line_width = 0.0;
    com.marker_size = 4.5;
    p.series.push_back(com);
    p.legend_above = true;
    // The links' lengths and the guides' offsets (signed: the point left of the guide's direction positive).
    std::vector<string> dimensions;
    for (const Pose::Bar& b : pose.bars) {
        if (b.symbol.empty()) continue;
        const double length = (pose.joints[static_cast<std::size_t>(b.a)].at - pose.joints[static_cast<std::size_t>(b.b)].at).norm();
        dimensions.push_back(name_markup(b.symbol, true) + " = " + significant(length) + " m");
    }
    for (const Pose::Guide& g : pose.guides) {
        if (g.offset_from < 0 || g.offset_symbol.empty()) continue;
        const double offset = cross(g.direction, pose.joints[static_cast<std::size_t>(g.offset_from)].at - g.point);
        dimensions.push_back(name_markup(g.offset_symbol, true) +
                             (std::abs(offset) < 1e-12 ? string(" = 0") : " = " + significant(offset) + " m"));
    }
    p.notes = {"linkage at " + pose_note + ", disc area " + string("\u221D") + " mass"};
    // Three dimensions a line, so that a six-bar's notes stay inside the axes.
    for (std::size_t k = 0; k < dimensions.size(); k += 3) {
        string line;
        for (std::size_t i = k; i < std::min(k + 3, dimensions.size()); ++i) line += (i == k ? "" : ", ") + dimensions[i];
        p.notes.push_back(line);
    }
    p.keep_clear = linkage_points(pose);
    for (const Vector2d& q : padded) p.keep_clear.emplace_back(q.x(), q.y());
    for (const DesignLook& look : designs_of(s))
        for (int l = 0; l < links; ++l) {
            std::vector<Vector2d> corners;
            for (const PointMassTrack& t : look.design->point_masses)
                if (t.link == l) corners.push_back(t.positions[static_cast<std::size_t>(j)]);
            if (corners.size() != 3) continue;
            for (int c = 0; c < 3; ++c)
                for (int k = 0; k <= 20; ++k) {
                    const Vector2d q = corners[c] + (corners[(c + 1) % 3] - corners[c]) * (k / 20.0);
                    p.keep_clear.emplace_back(q.x(), q.y());
                }
        }
    const std::vector<DesignLook> looks = designs_of(s);
    const int j_pose = j;
    p.underlay = [pose](cairo_t* cr, const Frame& f) { draw_linkage(cr, f, pose); };
    p.overlay = [=](cairo_t* cr, const Frame& f) {
        label_joints(cr, f, pose, style);
        for (const DesignLook& look : looks) {
            const DesignSolution& d = *look.design;
            // Triangles, one per designed link, then the discs.
            for (int l = 0; l < links; ++l) {
                std::vector<Vector2d> corners;
                for (const PointMassTrack& t : d.point_masses)
                    if (t.link == l) corners.push_back(t.positions[static_cast<std::size_t>(j_pose)]);
                if (corners.size() != 3) continue;
                cairo_move_to(cr, f.px(corners[0].x()), f.py(corners[0].y()));
                for (int c = 1; c <= 3; ++c) cairo_line_to(cr, f.px(corners[c % 3].x()), f.py(corners[c % 3].y()));
                set_colour(cr, look.colour);
                set_dash(cr, look.dash);
                cairo_set_line_width(cr, kDataLineWidth * 0.8);
                cairo_stroke(cr);
                set_dash(cr, kSolid);
            }
            for (const PointMassTrack& t : d.point_masses) {
                const Vector2d& q = t.positions[static_cast<std::size_t>(j_pose)];
                const double r = radius_per_sqrt_mass * std::sqrt(t.mass);
                cairo_new_sub_path(cr);
                cairo_arc(cr, f.px(q.x()), f.py(q.y()), r, 0, 2 * std::numbers::pi);
                set_colour(cr, look.filled ? look.colour : kBackgroundColour);
                cairo_fill_preserve(cr);
                set_colour(cr, look.colour);
                cairo_set_line_width(cr, kDiscLineWidth);
                cairo_stroke(cr);
            }
            for (const LinkCentre& c : link_centres(d, links, j_pose))
                draw_marker(cr, Marker::CentreOfMass, f.px(c.position.x()), f.py(c.position.y()), 4.5, look.colour, true);
        }
        // The links' names on them; the offset as a dimension normal to the slide when there is one.
        for (const Pose::Bar& b : pose.bars)
            if (!b.symbol.empty())
                label_link(cr, f, pose.joints[static_cast<std::size_t>(b.a)].at, pose.joints[static_cast<std::size_t>(b.b)].at,
                           name_markup(b.symbol, true), style);
        for (const Pose::Guide& g : pose.guides) {
            if (g.offset_from < 0) continue;
            const Vector2d& from = pose.joints[static_cast<std::size_t>(g.offset_from)].at;
            const Vector2d foot = g.point + g.direction * g.direction.dot(from - g.point);
            if ((foot - from).norm() * f.scale_x() > 6.0)
                dimension(cr, f, foot, from, 14.0, name_markup(g.offset_symbol, true), style);
        }
    };
    const double height = equal_scale_height(p, narrow, style, 0.45, 1.0);
    figures.push_back(single_panel("mechanism", "The linkage with both designs' equimomental point masses", narrow,
                                   height, std::move(p), style));
    return figures;
}

// Every figure of a solution, in the order of solution_figures: a table of builders, each named by the files
// it makes.
struct FigureBuilder {
    const char* files;
    std::vector<Figure> (*build)(const Solution&, const Layout&);
};
constexpr FigureBuilder kFigureBuilders[] = {
    {"fig3 and fig3a_torque, fig3b_force_x, fig3c_force_y", fig3_figures},
    {"motor_torque", motor_torque_figures},
    {"shaking_force_polar", shaking_force_polar_figures},
    {"centre_of_mass", centre_of_mass_figures},
    {"joint_loads", joint_loads_figures},
    {"coefficients", coefficients_figures},
    {"mechanism", mechanism_figures},
};

}  // namespace

std::vector<Figure> solution_figures(const Solution& s, const FigureOptions& options) {
    const double wide = double_width(options.preset), narrow = single_width(options.preset);
    const Layout layout{options, plot_style(options.preset), wide, narrow, options.preset.row_aspect * wide,
                        options.preset.panel_aspect * narrow};
    std::vector<Figure> figures;
    for (const FigureBuilder& builder : kFigureBuilders)
        for (Figure& figure : builder.build(s, layout)) figures.push_back(std::move(figure));
    return figures;
}

namespace {

// The Pareto figure's labels.

// A coefficient as Table 4 and `equibal sweep` print it: six significant digits, and "0" for rounding
// (at most 1e-9 of the largest value of the sweep). Two optima coincide when both coefficients print alike.
constexpr int kParetoDigits = 6;
string printed_coefficient(double value, double largest) {
    if (largest > 0.0 && std::abs(value) <= 1e-9 * largest) return "0";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", kParetoDigits, value);
    return buffer;
}

// The sweep's points in groups that print alike, each in the sweep's order, the groups by their first point.
std::vector<std::vector<std::size_t>> coinciding_groups(const std::vector<ParetoPoint>& front) {
    double largest4 = 0.0, largest5 = 0.0;
    for (const ParetoPoint& q : front)
        largest4 = std::max(largest4, std::abs(q.rms_force_coefficient)),
        largest5 = std::max(largest5, std::abs(q.rms_torque_coefficient));
    std::map<std::pair<string, string>, std::size_t> group_of;  // printed coefficients -> index in `groups`
    std::vector<std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < front.size(); ++i) {
        const auto [it, added] = group_of.try_emplace({printed_coefficient(front[i].rms_force_coefficient, largest4),
                                                       printed_coefficient(front[i].rms_torque_coefficient, largest5)},
                                                      groups.size());
        if (added) groups.emplace_back();
        groups[it->second].push_back(i);
    }
    return groups;
}

// "ν = 0.1–0.9" for a run of neighbours in the sweep, "ν = 0.1, 0.3" for others.
string group_label(const std::vector<ParetoPoint>& front, const std::vector<std::size_t>& group) {
    string text = kNuSym + " = ";
    for (std::size_t a = 0; a < group.size();) {
        std::size_t b = a;
        while (b + 1 < group.size() && group[b + 1] == group[b] + 1) ++b;
        if (a > 0) text += ", ";
        text += significant(front[group[a]].nu);
        if (b > a) text += "\u2013" + significant(front[group[b]].nu);
        a = b + 1;
    }
    return text;
}

}  // namespace

ParetoPoint trade_off_point(const Solution& s) {
    const Summary& q = s.summary;
    return {s.nu,
            s.balanced.objective,
            s.balanced.rms_force_coefficient,
            s.balanced.rms_torque_coefficient,
            q.torque.peak_change,
            q.force_x.peak_change,
            q.force_y.peak_change,
            {q.torque.peak_change.reduction(), q.force_x.peak_change.reduction(), q.force_y.peak_change.reduction()},
            s.balanced.z};
}

Figure pareto_figure(const std::vector<ParetoPoint>& front, const ParetoPoint& file_optimum,
                     const FigureOptions& options, std::shared_ptr<ParetoDrawing> drawn) {
    const PlotStyle style = plot_style(options.preset);
    const double width = single_width(options.preset);
    Plot p;
    p.x.label = "RMS " + kPiSym + "_{4} (force coefficient)";
    p.y.label = "RMS " + kPiSym + "_{5} (torque coefficient)";
    // The file's nu is one of the sweep's when it equals one to rounding (as Table 4 marks its row).
    std::optional<std::size_t> file_index;
    for (std::size_t i = 0; i < front.size(); ++i)
        if (std::abs(front[i].nu - file_optimum.nu) < 1e-12) file_index = i;
    // From zero (the ideal), a little below it on y so that markers on zero are not cut by the frame.
    double x_max = file_index ? 0.0 : file_optimum.rms_force_coefficient;
    double y_max = file_index ? 0.0 : file_optimum.rms_torque_coefficient;
    for (const ParetoPoint& q : front) x_max = std::max(x_max, q.rms_force_coefficient), y_max = std::max(y_max, q.rms_torque_coefficient);
    if (!(x_max > 0)) x_max = 1.0;
    if (!(y_max > 0)) y_max = 1.0;
    p.x = {p.x.label, -0.03 * x_max, 1.12 * x_max, true, 0.0, false};
    p.y = {p.y.label, -0.04 * y_max, 1.08 * y_max, true, 0.0, false};
    Series c;
    c.colour = kBalancedColour;
    c.marker = Marker::Circle;
    c.marker_size = 3.0;
    for (const ParetoPoint& q : front) c.x.push_back(q.rms_force_coefficient), c.y.push_back(q.rms_torque_coefficient);
    p.series.push_back(c);
    // The file's point: a ring round its optimum in the sweep, or a point of its own in the other colour.
    Series mine;
    mine.colour = kInitialColour;
    mine.line_width = 0.0;
    mine.marker = file_index ? Marker::Circle : Marker::Diamond;
    mine.marker_filled = !file_index;
    mine.marker_size = file_index ? 7.0 : 4.5;
    mine.label = "this file (" + kNuSym + " = " + significant(file_optimum.nu) + ")";
    const ParetoPoint& shown = file_index ? front[*file_index] : file_optimum;
    mine.x = {shown.rms_force_coefficient};
    mine.y = {shown.rms_torque_coefficient};
    p.series.push_back(mine);
    // The legend above the axes, where no label placed below can meet it.
    p.legend_above = true;
    // nu beside each group of points that print alike, placed clear of the markers and of each other.
    const std::vector<std::vector<std::size_t>> groups = coinciding_groups(front);
    p.overlay = [front, groups, style, mine, file_index, drawn](cairo_t* cr, const Frame& f) {
        TextStyle text;
        text.size = style.tick_label_size;
        text.h = HAlign::Left;
        text.v = VAlign::Top;
        // Markers' boxes: half the marker's width, its stroke and a little more.
        auto marker_box = [&](double x, double y, double size) {
            const double h = 0.5 * size * 1.2 + 0.4;
            return Rect{f.px(x) - h, f.py(y) - h, 2 * h, 2 * h};
        };
        std::vector<Rect> markers;
        for (const ParetoPoint& q : front) markers.push_back(marker_box(q.rms_force_coefficient, q.rms_torque_coefficient, 3.0));
        markers.push_back(marker_box(mine.x[0], mine.y[0], mine.marker_size));
        std::vector<Segment> curve;
        for (std::size_t i = 1; i < front.size(); ++i)
            curve.push_back({f.px(front[i - 1].rms_force_coefficient), f.py(front[i - 1].rms_torque_coefficient),
                             f.px(front[i].rms_force_coefficient), f.py(front[i].rms_torque_coefficient)});
        // Each group's point; a readable subset of them labelled when there are many: the file's point and
        // the two ends of the sweep, then round values of nu.
        std::vector<std::pair<double, double>> anchors;
        for (const std::vector<std::size_t>& g : groups)
            anchors.emplace_back(f.px(front[g.front()].rms_force_coefficient), f.py(front[g.front()].rms_torque_coefficient));
        auto group_of = [&](std::size_t point) {
            for (std::size_t k = 0; k < groups.size(); ++k)
                if (std::find(groups[k].begin(), groups[k].end(), point) != groups[k].end()) return k;
            return std::size_t{0};
        };
        std::vector<std::size_t> priority;
        if (file_index) priority.push_back(group_of(*file_index));
        for (std::size_t end : {std::size_t{0}, front.size() - 1})
            if (const std::size_t k = group_of(end); std::find(priority.begin(), priority.end(), k) == priority.end())
                priority.push_back(k);
        std::vector<double> nus;
        for (const std::vector<std::size_t>& g : groups) nus.push_back(front[g.front()].nu);
        const std::vector<std::size_t> labelled = readable_subset(nus, priority);
        std::vector<string> labels;
        std::vector<std::pair<double, double>> sizes;
        std::vector<TextBox> boxes;
        for (std::size_t k : labelled) {
            labels.push_back(group_label(front, groups[k]));
            boxes.push_back(measure_text(cr, labels.back(), text));
            sizes.emplace_back(boxes.back().width, boxes.back().height);
        }
        // The ring is larger than the points: labels of its point keep clear of it like of any marker.
        const std::vector<LabelSpot> spots =
            place_labels(anchors, labelled, sizes, 0.5 * 3.0 * 1.2 + 0.4, markers, curve, f.box);
        if (drawn) *drawn = ParetoDrawing{f, markers, {}, file_index.has_value(), file_index.value_or(0), mine.label};
        for (std::size_t l = 0; l < labelled.size(); ++l) {
            const LabelSpot& s = spots[l];
            if (s.leader) {
                // From the marker's edge, so that the line does not cross the point it names.
                const auto [ax, ay] = anchors[labelled[l]];
                const auto [ex, ey] = nearest_on(s.box, ax, ay);
                const double length = std::hypot(ex - ax, ey - ay), start = std::min(2.5, 0.5 * length);
                set_colour(cr, kLinkageColour);
                set_dash(cr, kSolid);
                cairo_set_line_width(cr, 0.4);
                cairo_move_to(cr, ax + (ex - ax) * start / length, ay + (ey - ay) * start / length);
                cairo_line_to(cr, ex, ey);
                cairo_stroke(cr);
            }
            draw_text(cr, labels[l], s.box.x - boxes[l].left, s.box.y - boxes[l].top, text);
            if (drawn) drawn->labels.push_back({labels[l], groups[labelled[l]], s.box, s.leader});
        }
    };
    return single_panel("pareto", "Force-moment trade-off of the balancing (Eq. 8 for nu from 0 to 1)", width,
                        options.preset.panel_aspect * width, std::move(p), style);
}

}  // namespace equibal::render
