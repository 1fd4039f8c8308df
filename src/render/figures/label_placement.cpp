#include "label_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace equibal::render {

namespace {

bool overlap(const Rect& a, const Rect& b, double gap) {
    return a.x < b.right() + gap && b.x < a.right() + gap && a.y < b.bottom() + gap && b.y < a.bottom() + gap;
}

bool inside(const Rect& inner, const Rect& outer, double pad) {
    return inner.x >= outer.x + pad && inner.right() <= outer.right() - pad && inner.y >= outer.y + pad &&
           inner.bottom() <= outer.bottom() - pad;
}

Rect grown(const Rect& r, double by) { return {r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by}; }

// Whether the segment crosses the rectangle (Liang-Barsky clipping).
bool crosses(const Segment& s, const Rect& r) {
    double t0 = 0.0, t1 = 1.0;
    const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {s.x0 - r.x, r.right() - s.x0, s.y0 - r.y, r.bottom() - s.y0};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0.0) {
            if (q[k] < 0.0) return false;
        } else {
            const double t = q[k] / p[k];
            if (p[k] < 0.0) t0 = std::max(t0, t);
            else t1 = std::min(t1, t);
        }
    }
    return t0 <= t1;
}

bool segments_cross(const Segment& a, const Segment& b) {
    auto side = [](double ax, double ay, double bx, double by, double cx, double cy) {
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    };
    const double d1 = side(a.x0, a.y0, a.x1, a.y1, b.x0, b.y0), d2 = side(a.x0, a.y0, a.x1, a.y1, b.x1, b.y1);
    const double d3 = side(b.x0, b.y0, b.x1, b.y1, a.x0, a.y0), d4 = side(b.x0, b.y0, b.x1, b.y1, a.x1, a.y1);
    return d1 * d2 < 0.0 && d3 * d4 < 0.0;
}

double distance(const std::pair<double, double>& a, const std::pair<double, double>& b) {
    return std::hypot(a.first - b.first, a.second - b.second);
}

// Items (rectangles or segments, by index) bucketed on a uniform grid of square cells over `area`. An item
// or a query outside the area falls into the nearest edge cells, so nothing is ever missed: a query visits
// every item whose cells it shares, each once, and the caller tests the item itself.
class Grid {
public:
    Grid(const Rect& area, double cell)
        : area_(area),
          cell_(cell),
          columns_(std::max(1, static_cast<int>(std::ceil(area.width / cell)))),
          rows_(std::max(1, static_cast<int>(std::ceil(area.height / cell)))),
          cells_(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_)) {}

    void add(std::size_t item, const Rect& box) {
        cells_in(box, [&](std::size_t c) { cells_[c].push_back(item); });
        seen_.resize(std::max(seen_.size(), item + 1), 0);
    }
    void add(std::size_t item, const Segment& s) {
        cells_along(s, [&](std::size_t c) { cells_[c].push_back(item); });
        seen_.resize(std::max(seen_.size(), item + 1), 0);
    }
    // f(item) for each item that shares a cell with `box` (or `s`), each once.
    template <class F>
    void visit(const Rect& box, F&& f) const {
        ++stamp_;
        cells_in(box, [&](std::size_t c) { visit_cell(c, f); });
    }
    template <class F>
    void visit(const Segment& s, F&& f) const {
        ++stamp_;
        cells_along(s, [&](std::size_t c) { visit_cell(c, f); });
    }

private:
    int index(double v, double origin, int count) const {
        const double k = std::floor((v - origin) / cell_);
        if (!(k > 0.0)) return 0;  // also NaN
        return k >= count - 1 ? count - 1 : static_cast<int>(k);
    }
    int column(double x) const { return index(x, area_.x, columns_); }
    int row(double y) const { return index(y, area_.y, rows_); }
    std::size_t cell(int c, int r) const { return static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(c); }

    template <class F>
    void cells_in(const Rect& box, F&& f) const {
        for (int r = row(box.y); r <= row(box.bottom()); ++r)
            for (int c = column(box.x); c <= column(box.right()); ++c) f(cell(c, r));
    }
    // The cells the segment passes through, column by column: in each column, the rows between the
    // segment's heights at the column's two edges (clipped to the segment).
    template <class F>
    void cells_along(const Segment& s, F&& f) const {
        const double x_lo = std::min(s.x0, s.x1), x_hi = std::max(s.x0, s.x1);
        const int c0 = column(x_lo), c1 = column(x_hi);
        const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
        auto y_at = [&](double x) { return dx == 0.0 ? s.y0 : s.y0 + (x - s.x0) * dy / dx; };
        for (int c = c0; c <= c1; ++c) {
            const double xa = c == c0 ? x_lo : area_.x + c * cell_, xb = c == c1 ? x_hi : area_.x + (c + 1) * cell_;
            const double ya = dx == 0.0 ? std::min(s.y0, s.y1) : y_at(xa), yb = dx == 0.0 ? std::max(s.y0, s.y1) : y_at(xb);
            for (int r = row(std::min(ya, yb)); r <= row(std::max(ya, yb)); ++r) f(cell(c, r));
        }
    }
    template <class F>
    void visit_cell(std::size_t c, F& f) const {
        for (std::size_t item : cells_[c]) {
            if (seen_[item] == stamp_) continue;
            seen_[item] = stamp_;
            f(item);
        }
    }

    Rect area_;
    double cell_;
    int columns_, rows_;
    std::vector<std::vector<std::size_t>> cells_;
    mutable std::vector<unsigned> seen_;
    mutable unsigned stamp_ = 0;
};

}  // namespace

std::pair<double, double> nearest_on(const Rect& r, double x, double y) {
    return {std::clamp(x, r.x, r.right()), std::clamp(y, r.y, r.bottom())};
}

std::vector<std::size_t> readable_subset(const std::vector<double>& values, const std::vector<std::size_t>& priority,
                                         std::size_t most) {
    std::vector<std::size_t> taken;
    if (values.size() <= most) {
        for (std::size_t i = 0; i < values.size(); ++i) taken.push_back(i);
        return taken;
    }
    std::vector<bool> is_taken(values.size(), false);
    auto take = [&](std::size_t i) {
        if (is_taken[i] || taken.size() == most) return;
        is_taken[i] = true;
        taken.push_back(i);
    };
    for (std::size_t i : priority) take(i);
    // The points by value, to find the one nearest a round value by bisection.
    std::vector<std::size_t> by_value(values.size());
    for (std::size_t i = 0; i < by_value.size(); ++i) by_value[i] = i;
    std::sort(by_value.begin(), by_value.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
    const double lo = values[by_value.front()], hi = values[by_value.back()];
    auto nearest = [&](double target) {
        const auto above = std::lower_bound(by_value.begin(), by_value.end(), target,
                                            [&](std::size_t i, double t) { return values[i] < t; });
        if (above == by_value.begin()) return *above;
        if (above == by_value.end()) return by_value.back();
        return target - values[*(above - 1)] <= values[*above] - target ? *(above - 1) : *above;
    };
    // Round values, coarse to fine (steps of 1, 0.5, 0.2, 0.1, 0.05, ... times a power of ten), a whole level
    // at a time while it fits: the labels read like a sweep of few steps (nu = 0, 0.1, ..., 1).
    const double range = hi - lo;
    if (!(range > 0.0)) return taken;
    double step = std::pow(10.0, std::ceil(std::log10(range)));
    for (int level = 0; step > range / (10.0 * static_cast<double>(most)); ++level) {
        std::vector<std::size_t> candidates;
        for (double k = std::ceil(lo / step); k * step <= hi + 1e-9 * range; k += 1.0) {
            const std::size_t i = nearest(k * step);
            if (!is_taken[i] && std::abs(values[i] - k * step) <= 0.5 * step &&
                std::find(candidates.begin(), candidates.end(), i) == candidates.end())
                candidates.push_back(i);
        }
        if (taken.size() + candidates.size() > most) break;
        for (std::size_t i : candidates) take(i);
        step *= level % 3 == 1 ? 0.4 : 0.5;  // 1 -> 0.5 -> 0.2 -> 0.1 -> 0.05 -> ...
    }
    std::sort(taken.begin(), taken.end());
    return taken;
}

std::vector<LabelSpot> place_labels(const std::vector<std::pair<double, double>>& anchors,
                                    const std::vector<std::size_t>& labelled,
                                    const std::vector<std::pair<double, double>>& sizes, double radius,
                                    const std::vector<Rect>& markers, const std::vector<Segment>& curve,
                                    const Rect& axes) {
    constexpr double kGap = 1.0;     // between a label and anything else [pt]
    constexpr double kBeside = 2.0;  // between a label beside its point and the marker [pt]
    constexpr double kNear = 8.0;    // markers this close to a point overlap its own: its leader may leave them
    constexpr double kCell = 8.0;    // the grid's cells [pt]: about a label's height
    Grid marker_grid(axes, kCell), curve_grid(axes, kCell), anchor_grid(axes, kCell);
    for (std::size_t m = 0; m < markers.size(); ++m) marker_grid.add(m, markers[m]);
    for (std::size_t c = 0; c < curve.size(); ++c) curve_grid.add(c, curve[c]);
    for (std::size_t a = 0; a < anchors.size(); ++a)
        anchor_grid.add(a, Rect{anchors[a].first, anchors[a].second, 0.0, 0.0});

    const std::size_t n = labelled.size();
    auto anchor = [&](std::size_t i) { return anchors[labelled[i]]; };
    std::vector<LabelSpot> spots(n);
    std::vector<bool> done(n, false);
    std::vector<Rect> placed;
    std::vector<Segment> leaders;
    auto leader_of = [&](std::size_t i, const Rect& box) {
        const auto [ax, ay] = anchor(i);
        const auto [ex, ey] = nearest_on(box, ax, ay);
        return Segment{ax, ay, ex, ey};
    };
    // What a label at `box` (with a leader or not) would be in the way of, or have in its way.
    auto conflicts_of = [&](std::size_t i, const Rect& box, bool leader) {
        int count = inside(box, axes, 1.0) ? 0 : 1;
        marker_grid.visit(grown(box, kGap), [&](std::size_t m) { count += overlap(box, markers[m], kGap); });
        for (const Rect& other : placed) count += overlap(box, other, kGap);
        for (const Segment& l : leaders) count += crosses(l, box);
        if (leader) {
            const Segment line = leader_of(i, box);
            for (const Rect& other : placed) count += crosses(line, other);
            for (const Segment& l : leaders) count += segments_cross(line, l);
            marker_grid.visit(line, [&](std::size_t k) {
                const Rect& m = markers[k];
                const std::pair<double, double> centre{m.x + 0.5 * m.width, m.y + 0.5 * m.height};
                if (distance(centre, anchor(i)) > kNear) count += crosses(line, m);
            });
        }
        return count;
    };
    auto on_curve = [&](const Rect& box) {
        bool hit = false;
        curve_grid.visit(box, [&](std::size_t c) { hit = hit || crosses(curve[c], box); });
        return hit;
    };
    auto take = [&](std::size_t i, const Rect& box, bool leader) {
        spots[i] = {box, leader};
        done[i] = true;
        placed.push_back(box);
        if (leader) leaders.push_back(leader_of(i, box));
    };

    // From the top of the page down.
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return anchor(a).second < anchor(b).second - 0.5; });

    // 1. Beside the point, where nothing is in the way and it is off the curve, and where no other point
    //    (labelled or not) is so close that the label could be taken for its.
    for (const std::size_t i : order) {
        const auto [ax, ay] = anchor(i);
        const auto [w, h] = sizes[i];
        bool crowded = false;
        anchor_grid.visit(Rect{ax - 0.8 * h, ay - 0.8 * h, 1.6 * h, 1.6 * h}, [&](std::size_t k) {
            crowded = crowded || (k != labelled[i] && distance(anchors[k], anchor(i)) < 0.8 * h);
        });
        if (crowded) continue;
        const double r = radius + kBeside, d = 0.7 * r;
        const Rect beside[] = {{ax + r, ay - 0.5 * h, w, h},     {ax - r - w, ay - 0.5 * h, w, h},
                               {ax - 0.5 * w, ay - r - h, w, h}, {ax - 0.5 * w, ay + r, w, h},
                               {ax + d, ay - d - h, w, h},       {ax + d, ay + d, w, h},
                               {ax - d - w, ay - d - h, w, h},   {ax - d - w, ay + d, w, h}};
        for (const Rect& box : beside) {
            if (conflicts_of(i, box, false) == 0 && !on_curve(box)) {
                take(i, box, false);
                break;
            }
        }
    }

    // 2. The rest in columns: runs of labels (top down) whose points are close together.
    std::vector<std::vector<std::size_t>> runs;
    for (const std::size_t i : order) {
        if (done[i]) continue;
        if (!runs.empty() && distance(anchor(i), anchor(runs.back().back())) < 20.0) {
            runs.back().push_back(i);
            continue;
        }
        runs.push_back({i});
    }
    for (const std::vector<std::size_t>& run : runs) {
        double row = 0.0, widest = 0.0, mean_y = 0.0, left = axes.right(), right = axes.x;
        for (std::size_t i : run) {
            row = std::max(row, sizes[i].second);
            widest = std::max(widest, sizes[i].first);
            mean_y += anchor(i).second / static_cast<double>(run.size());
            left = std::min(left, anchor(i).first), right = std::max(right, anchor(i).first);
        }
        row += 1.0;  // a point between rows, so that a leader ends on its own label only
        const double height = row * static_cast<double>(run.size());
        double best_cost = std::numeric_limits<double>::infinity();
        std::vector<Rect> best;
        for (const int side : {1, -1}) {
            for (double dx = radius + 6.0; dx < axes.width; dx += 4.0) {
                // Labels flush against the column's inner edge: left-aligned on the right, right-aligned on the left.
                const double edge = side > 0 ? right + dx : left - dx;
                if (side > 0 ? edge + widest > axes.right() : edge - widest < axes.x) break;
                for (double top = axes.y; top + height <= axes.bottom(); top += 0.5 * row) {
                    std::vector<Rect> boxes;
                    double cost = 0.0;
                    for (std::size_t j = 0; j < run.size(); ++j) {
                        const double w = sizes[run[j]].first, y = top + row * static_cast<double>(j);
                        boxes.push_back({side > 0 ? edge : edge - w, y, w, sizes[run[j]].second});
                        const Segment l = leader_of(run[j], boxes.back());
                        cost += std::hypot(l.x1 - l.x0, l.y1 - l.y0);
                    }
                    cost += std::abs(top + 0.5 * height - mean_y) * 0.25 + (side > 0 ? 0.0 : 5.0);
                    if (cost >= best_cost) continue;
                    bool clear = true;
                    for (std::size_t j = 0; j < run.size() && clear; ++j) {
                        clear = conflicts_of(run[j], boxes[j], true) == 0 && !on_curve(boxes[j]);
                        const Segment line = leader_of(run[j], boxes[j]);
                        for (std::size_t k = 0; k < run.size() && clear; ++k)
                            if (k != j) clear = !crosses(line, boxes[k]) && !segments_cross(line, leader_of(run[k], boxes[k]));
                    }
                    if (clear) best_cost = cost, best = boxes;
                }
            }
        }
        if (!best.empty())
            for (std::size_t j = 0; j < run.size(); ++j) take(run[j], best[j], true);
    }

    // 3. Anything left: the free place nearest its point (fewest conflicts if none is free), with a leader.
    for (const std::size_t i : order) {
        if (done[i]) continue;
        const auto [ax, ay] = anchor(i);
        const auto [w, h] = sizes[i];
        std::pair<int, double> best_score{std::numeric_limits<int>::max(), 0.0};
        Rect best{ax + radius + kBeside, ay - 0.5 * h, w, h};
        for (double y = axes.y; y + h <= axes.bottom(); y += 0.5 * h)
            for (double x = axes.x; x + w <= axes.right(); x += 2.0) {
                const Rect box{x, y, w, h};
                const Segment l = leader_of(i, box);
                const std::pair<int, double> score{conflicts_of(i, box, true) + (on_curve(box) ? 1 : 0),
                                                   std::hypot(l.x1 - l.x0, l.y1 - l.y0)};
                if (score < best_score) best_score = score, best = box;
            }
        take(i, best, true);
    }
    return spots;
}

}  // namespace equibal::render
