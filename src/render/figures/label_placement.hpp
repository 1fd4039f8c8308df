#pragma once
// Where the Pareto figure's labels go (figures.cpp, pareto_figure): which of the sweep's points get a label
// when there are too many to read, and where each label sits, clear of the markers, of the curve and of
// each other. Everything is in points on the page.
//
// The cost is linear in the number of points (issue 21: a sweep of 1001 steps spent 100 s here): at most
// kMostLabels labels are placed, and what a candidate box meets among the markers and the curve is looked
// up in a uniform grid over the axes, so each test costs the items near the box, not all of them.
#include <cstddef>
#include <utility>
#include <vector>

#include "../plot/plot.hpp"

namespace equibal::render {

// Up to this many labels a figure labels every point; beyond, a readable subset of this many at most.
inline constexpr std::size_t kMostLabels = 12;

struct Segment {
    double x0, y0, x1, y1;
};

struct LabelSpot {
    Rect box;
    bool leader;  // a line joins the label to its point
};

// The point of `r` nearest to (x, y): where a leader line ends.
std::pair<double, double> nearest_on(const Rect& r, double x, double y);

// Which of `values` (nu, one per point to label) get a label: all of them when there are at most `most`;
// otherwise at most `most`: first those in `priority` (the points a reader must find first: the file's,
// the ends), then those nearest round values, coarse to fine (0, 1; 0.5; 0.2, 0.4, ...; 0.1, 0.3, ...), a
// whole level while it fits, so that a long sweep is labelled like a short one. Returns indices into
// `values`, in increasing order.
std::vector<std::size_t> readable_subset(const std::vector<double>& values, const std::vector<std::size_t>& priority,
                                         std::size_t most = kMostLabels);

// Places a label for each of `labelled` (indices into `anchors`; `sizes` in the same order as
// `labelled`, the anchor's marker of half-size `radius`) inside `axes`, clear of every marker box, of
// the other labels and their leader lines, and off the curve where it can. First each label beside its
// point (right, left, above, below, the diagonals), taken only where nothing is in the way and where no
// other anchor is so close that the label could be taken for its. Labels of points too close together
// for that are then set as a column beside the group, in the points' order from the top so that their
// leader lines do not cross, at the nearest place where the whole column is clear. A label that fits
// neither goes to the free place nearest its point, with a leader. Returns one spot per `labelled`.
std::vector<LabelSpot> place_labels(const std::vector<std::pair<double, double>>& anchors,
                                    const std::vector<std::size_t>& labelled,
                                    const std::vector<std::pair<double, double>>& sizes, double radius,
                                    const std::vector<Rect>& markers, const std::vector<Segment>& curve,
                                    const Rect& axes);

}  // namespace equibal::render
