#pragma once
// The parts a linkage is drawn with besides its bars, from the description alone (no joint or link is
// known by name), shared by the figures and the animation so that both draw the same parts:
// - a plate for a link with three or more points: the convex hull of its points;
// - a guide's line at any pose: fixed, or through two points of the moving link that carries it;
// - a slot in a moving link: the stretch of the carrier's line that the block's point runs over in a turn.
// Poses are the positions of Solution::points in their order (a state's, or a frame's between two states).
#include <vector>

#include "core/solution.hpp"

namespace equibal::render {

// The convex hull of `points`, counter-clockwise, without collinear vertices (Andrew's monotone chain).
std::vector<Vector2d> convex_hull(std::vector<Vector2d> points);

// The plate of every link with three or more points at `pose`: its outline, and the link's index.
struct Plate {
    int link = -1;
    std::vector<Vector2d> outline;  // counter-clockwise
};
std::vector<Plate> plates_at(const Solution& s, const std::vector<Vector2d>& pose);

struct GuideLine {
    Vector2d point, direction;  // direction unit
};
// Guide g's line at `pose`.
GuideLine guide_line(const Solution& s, const Guide& g, const std::vector<Vector2d>& pose);
// The point of guide g's block (its link's first joint) at `pose`.
Vector2d block_point(const Solution& s, const Guide& g, const std::vector<Vector2d>& pose);

// Where the block's point runs along a slot over the turn: [lo, hi] of its distance along the line from the
// line's first point, the same in every pose (the line is fixed in its carrier).
struct SlotRange {
    double lo = 0.0, hi = 0.0;  // [m]
};
SlotRange slot_range(const Solution& s, const Guide& g);

// Every point's position at state j, in the order of Solution::points.
std::vector<Vector2d> pose_at_state(const Solution& s, std::size_t j);

}  // namespace equibal::render
