#include "linkage_parts.hpp"

#include <algorithm>
#include <limits>

namespace equibal::render {

std::vector<Vector2d> convex_hull(std::vector<Vector2d> points) {
    std::sort(points.begin(), points.end(),
              [](const Vector2d& a, const Vector2d& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    if (points.size() < 3) return points;
    std::vector<Vector2d> hull(2 * points.size());
    std::size_t k = 0;
    // The lower chain left to right, then the upper right to left, each turning counter-clockwise only.
    auto add = [&](const Vector2d& p, std::size_t floor) {
        while (k >= floor + 2 && cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0.0) --k;
        hull[k++] = p;
    };
    for (const Vector2d& p : points) add(p, 0);
    const std::size_t lower = k - 1;
    for (std::size_t i = points.size() - 1; i-- > 0;) add(points[i], lower);
    hull.resize(k - 1);  // the last point is the first
    return hull;
}

std::vector<Vector2d> pose_at_state(const Solution& s, std::size_t j) {
    std::vector<Vector2d> pose;
    pose.reserve(s.points.size());
    for (const NamedPoint& p : s.points) pose.push_back(p.positions[j]);
    return pose;
}

std::vector<Plate> plates_at(const Solution& s, const std::vector<Vector2d>& pose) {
    std::vector<Plate> plates;
    for (std::size_t l = 0; l < s.links.size(); ++l) {
        const Link& link = s.links[l];
        if (link.joints.size() < 3) continue;
        std::vector<Vector2d> points;
        for (const std::string& name : link.joints) points.push_back(pose[static_cast<std::size_t>(s.point_index(name))]);
        plates.push_back({static_cast<int>(l), convex_hull(std::move(points))});
    }
    return plates;
}

GuideLine guide_line(const Solution& s, const Guide& g, const std::vector<Vector2d>& pose) {
    if (g.fixed()) return {g.point, g.direction.normalized()};
    const Vector2d a = pose[static_cast<std::size_t>(s.point_index(g.line_points.at(0)))];
    const Vector2d b = pose[static_cast<std::size_t>(s.point_index(g.line_points.at(1)))];
    return {a, (b - a).normalized()};
}

Vector2d block_point(const Solution& s, const Guide& g, const std::vector<Vector2d>& pose) {
    const Link& on = s.links[static_cast<std::size_t>(s.link_index(g.link))];
    return pose[static_cast<std::size_t>(s.point_index(on.joints.at(0)))];
}

SlotRange slot_range(const Solution& s, const Guide& g) {
    SlotRange range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (std::size_t j = 0; j < s.crank_angle_deg.size(); ++j) {
        const std::vector<Vector2d> pose = pose_at_state(s, j);
        const GuideLine line = guide_line(s, g, pose);
        const double t = line.direction.dot(block_point(s, g, pose) - line.point);
        range.lo = std::min(range.lo, t), range.hi = std::max(range.hi, t);
    }
    return range;
}

}  // namespace equibal::render
