#include "animation_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "../plot/linkage_parts.hpp"

namespace equibal::render {
namespace {

constexpr double kPi = std::numbers::pi;

// Heights of the frame's bands in units (pixels of a 720-pixel-tall frame).
constexpr double kTitleBand = 46.0;
constexpr double kLegendBand = 34.0;
constexpr double kStripBand = 190.0;
constexpr double kPanelMargin = 26.0;  // between the mechanism's extent and the panel's edge
constexpr double kBlockHalfLength = 22.0, kBlockHalfHeight = 11.0;  // the slider's block
constexpr double kMomentRadius = 30.0;  // of the shaking moment's arc around the origin
// The view keeps the origin at least this far inside the mechanism's extent: the dial around it, in full.
constexpr double kDialReach = kMomentRadius + 10.0;

// The longest force arrow, as a fraction of the panel's height; the largest moment's arc sweep.
constexpr double kLongestArrow = 0.30;
constexpr double kLargestSweep = 1.5 * kPi;

gl::Rgba rgba(const Colour& c, double alpha = 1.0) {
    return {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), static_cast<float>(alpha)};
}
// `c` mixed with white: an opaque light tint (overlapping strokes of it do not darken, as alpha would).
gl::Rgba tint(const Colour& c, double strength) {
    auto mix = [strength](double v) { return static_cast<float>(1.0 - strength * (1.0 - v)); };
    return {mix(c.r), mix(c.g), mix(c.b), 1.0f};
}

constexpr Colour kLinkFill{0.72, 0.72, 0.72};   // as the figures draw links
constexpr Colour kPartFill{0.90, 0.90, 0.90};   // slider block and pivot
const gl::Rgba kWhite = rgba(kBackgroundColour);
const gl::Rgba kLoadColour = rgba(kTextColour);

// Where an angle falls among the states: between states j and j + 1, a fraction t of the way.
struct Bracket {
    std::size_t j;
    double t;
};

Bracket bracket(const std::vector<double>& angles, double angle) {
    const auto upper = std::upper_bound(angles.begin(), angles.end(), angle);
    if (upper == angles.begin()) return {0, 0.0};
    if (upper == angles.end()) return {angles.size() - 2, 1.0};
    const std::size_t j = static_cast<std::size_t>(upper - angles.begin()) - 1;
    const double span = angles[j + 1] - angles[j];
    return {j, span > 0 ? (angle - angles[j]) / span : 0.0};
}

template <class T>
T at(const std::vector<T>& series, const Bracket& b) {
    return series[b.j] + b.t * (series[b.j + 1] - series[b.j]);
}

gl::Point point(double x, double y) { return {static_cast<float>(x), static_cast<float>(y)}; }
gl::Point offset(gl::Point p, double dx, double dy) { return point(p.x + dx, p.y + dy); }

}  // namespace

AnimationScene::AnimationScene(const Solution& solution, int frames, int width, int height)
    : solution_(solution), frames_(frames), width_(width), height_(height), unit_(height / 720.0) {
    if (frames < 2) throw std::invalid_argument("an animation needs at least 2 frames");
    if (width < 64 || height < 64) throw std::invalid_argument("a frame needs at least 64 x 64 pixels");
    const Solution& s = solution_;
    if (s.crank_angle_deg.size() < 2) throw std::invalid_argument("the solution has fewer than 2 states");
    const auto fixed = std::find_if(s.points.begin(), s.points.end(), [&](const NamedPoint& p) { return s.is_ground_pivot(p); });
    if (fixed == s.points.end()) throw std::invalid_argument("the solution has no ground pivot");
    pivot_ = static_cast<int>(fixed - s.points.begin());
    if (s.initial.point_masses.empty() || s.balanced.point_masses.empty())
        throw std::invalid_argument("the solution has no point masses");

    // Bands: title, the two panels, the legend, the strip of curves.
    const double u = unit_;
    title_band_ = {0, 0, double(width), kTitleBand * u};
    strip_ = {0, height - kStripBand * u, double(width), kStripBand * u};
    legend_band_ = {0, strip_.y - kLegendBand * u, double(width), kLegendBand * u};
    const double panel_top = title_band_.bottom(), panel_height = legend_band_.y - panel_top;
    panels_[0] = {0, panel_top, 0.5 * width, panel_height};
    panels_[1] = {0.5 * width, panel_top, 0.5 * width, panel_height};

    // One scale for both panels, fitting everything either design puts anywhere over the turn, and the
    // moment's dial around the origin.
    Vector2d lo = Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    auto grow = [&](const Vector2d& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    };
    for (const NamedPoint& p : s.points)
        for (const Vector2d& q : p.positions) grow(q);
    for (const DesignSolution* d : {&s.initial, &s.balanced}) {
        for (const PointMassTrack& t : d->point_masses) {
            heaviest_point_mass_ = std::max(heaviest_point_mass_, t.mass);
            for (const Vector2d& q : t.positions) grow(q);
        }
        for (const Vector2d& q : d->centre_of_mass) grow(q);
    }
    const double room_x = panels_[0].width - 2 * kPanelMargin * u, room_y = panel_height - 2 * kPanelMargin * u;
    auto fit = [&](const Vector2d& from, const Vector2d& to) {
        const Vector2d extent = (to - from).cwiseMax(Vector2d::Constant(1e-9));
        scale_ = std::min(room_x / extent.x(), room_y / extent.y());
        world_centre_ = 0.5 * (from + to);
    };
    fit(lo, hi);
    // The dial's reach in metres depends on the scale it sets: a few rounds of the fixed point (the scale only
    // shrinks, each round less). A linkage around the origin (its crank pivot there) already holds the dial.
    const Vector2d origin = Vector2d::Zero();
    for (int round = 0; round < 8; ++round) {
        const Vector2d reach = Vector2d::Constant(kDialReach * u / scale_);
        const Vector2d grown_lo = lo.cwiseMin(origin - reach), grown_hi = hi.cwiseMax(origin + reach);
        if (grown_lo == lo && grown_hi == hi) break;
        lo = grown_lo, hi = grown_hi;
        fit(lo, hi);
    }

    // Loads: the shaking screw as the solution and the strip give it, the moment about the origin.
    for (const DesignSolution* d : {&s.initial, &s.balanced})
        for (const Screw& w : d->shaking) {
            largest_force_ = std::max(largest_force_, Vector2d(w[1], w[2]).norm());
            largest_moment_ = std::max(largest_moment_, std::abs(w[0]));
        }
    // The longest arrow stays inside the panel whichever way it points.
    double room = kLongestArrow * panel_height;
    for (int k = 0; k < 2; ++k) {
        const gl::Point p = to_pixel(k, origin);
        const PixelBox& b = panels_[static_cast<std::size_t>(k)];
        room = std::min({room, p.x - b.x, b.right() - p.x, p.y - b.y, b.bottom() - p.y});
    }
    room -= 6 * u;
    force_scale_ = largest_force_ > 0 ? std::max(room, 0.0) / largest_force_ : 0.0;
    moment_scale_ = largest_moment_ > 0 ? kLargestSweep / largest_moment_ : 0.0;
}

double AnimationScene::crank_angle_deg(int frame) const { return 360.0 * frame / frames_; }

const DesignSolution& AnimationScene::design(int panel) const {
    return panel == kInitialPanel ? solution_.initial : solution_.balanced;
}

const Colour& AnimationScene::colour(int panel) const {
    return panel == kInitialPanel ? kInitialColour : kBalancedColour;
}

gl::Point AnimationScene::to_pixel(int panel, const Vector2d& world) const {
    const PixelBox& b = panels_[static_cast<std::size_t>(panel)];
    return point(b.x + 0.5 * b.width + scale_ * (world.x() - world_centre_.x()),
                 b.y + 0.5 * b.height - scale_ * (world.y() - world_centre_.y()));  // y up in the world
}

DesignPose AnimationScene::pose(int panel, int frame) const {
    const Solution& s = solution_;
    const DesignSolution& d = design(panel);
    const Bracket b = bracket(s.crank_angle_deg, crank_angle_deg(frame));
    DesignPose pose;
    for (const NamedPoint& p : s.points) pose.points.push_back(at(p.positions, b));
    for (const PointMassTrack& t : d.point_masses) pose.point_masses.push_back(at(t.positions, b));
    pose.centre_of_mass = at(d.centre_of_mass, b);
    const Screw w = at(d.shaking, b);
    pose.shaking = w;
    pose.force = {w[1], w[2]};
    pose.moment = w[0];
    return pose;
}

float AnimationScene::disc_radius(double mass) const {
    if (!(heaviest_point_mass_ > 0.0)) return 0.0f;
    return static_cast<float>(4.5 * unit_ * std::sqrt(mass / heaviest_point_mass_));
}

gl::ShapeList AnimationScene::background_shapes() const {
    gl::ShapeList shapes;
    shapes.reserve(2048);
    for (int panel : {kInitialPanel, kBalancedPanel}) add_background(shapes, panel);
    return shapes;
}

gl::ShapeList AnimationScene::shapes(int frame) const {
    gl::ShapeList shapes;
    shapes.reserve(256);
    for (int panel : {kInitialPanel, kBalancedPanel}) add_mechanism(shapes, panel, frame);
    return shapes;
}

gl::Bounds AnimationScene::clip_box(int panel) const {
    const PixelBox& box = panels_[static_cast<std::size_t>(panel)];
    return {static_cast<float>(box.x), static_cast<float>(box.y), static_cast<float>(box.right()),
            static_cast<float>(box.bottom())};
}

// The guides, the paths of the links' ends about the ground pivots, the centre of mass's locus and the
// ground pivots.
void AnimationScene::add_background(gl::ShapeList& shapes, int panel) const {
    const Solution& s = solution_;
    const DesignSolution& d = design(panel);
    const PixelBox& box = panels_[static_cast<std::size_t>(panel)];
    const gl::Bounds clip = clip_box(panel);
    const double u = unit_;
    const float uf = static_cast<float>(u);
    const Colour& colour = this->colour(panel);
    auto add = [&](gl::Shape shape) {
        shape.clip = clip;
        shapes.push_back(shape);
    };
    auto px = [&](const Vector2d& w) { return to_pixel(panel, w); };
    const Vector2d pivot = s.points[static_cast<std::size_t>(pivot_)].positions.front();

    // The slide guide: its surface under the slider block, on the side away from the pivot, hatched across
    // the panel.
    for (const Guide& g : s.guides) {
        if (!g.fixed()) continue;  // a slot turns with its carrier: drawn with the links
        const Vector2d direction = g.direction.normalized();
        Vector2d away = rotate90(direction);
        const double side = away.dot(pivot - g.point);
        if (side > 1e-12 || (std::abs(side) <= 1e-12 && away.y() > 0)) away = -away;
        const Vector2d surface = g.point + away * (kBlockHalfHeight * u / scale_);
        // The panel's corners along the guide: where the guide crosses it.
        double t0 = 1e300, t1 = -1e300;
        for (double x : {box.x, box.right()})
            for (double y : {box.y, box.bottom()}) {
                const Vector2d corner(world_centre_.x() + (x - box.x - 0.5 * box.width) / scale_,
                                      world_centre_.y() - (y - box.y - 0.5 * box.height) / scale_);
                const double t = direction.dot(corner - surface);
                t0 = std::min(t0, t), t1 = std::max(t1, t);
            }
        add(gl::segment(px(surface + t0 * direction), px(surface + t1 * direction), 1.4 * u, rgba(kLinkageColour)));
        const double spacing = 10 * u / scale_;
        const Vector2d hatch = (away - direction).normalized() * (7 * u / scale_);
        for (double t = std::floor(t0 / spacing) * spacing; t < t1 + spacing; t += spacing) {
            const Vector2d a = surface + t * direction;
            add(gl::segment(px(a), px(a + hatch), 0.9 * u, rgba(kLinkageColour)));
        }
    }

    // Where the end of each link pivoted to the ground goes: a faint circle for a crank, an arc for a rocker.
    for (const Link& link : s.links) {
        if (link.joints.size() != 2 || !s.point(link.joints[0]).fixed) continue;
        const std::vector<Vector2d>& end = s.point(link.joints[1]).positions;
        for (std::size_t j = 0; j + 1 < end.size(); ++j)
            add(gl::segment(px(end[j]), px(end[j + 1]), 1.0f * u, tint(kLinkageColour, 0.35)));
    }

    // The whole mechanism's centre of mass over the turn: its locus (a point when the force is balanced).
    {
        const gl::Rgba locus = tint(colour, 0.55);
        for (std::size_t j = 0; j + 1 < d.centre_of_mass.size(); ++j)
            add(gl::segment(px(d.centre_of_mass[j]), px(d.centre_of_mass[j + 1]), 1.8 * u, locus));
    }

    // The moment's dial around the origin: a faint circle with a tick where the arc of the shaking moment
    // starts (straight above the origin), so that a short arc still reads as a moment about it.
    {
        const gl::Point o = px(Vector2d::Zero());
        add(gl::arc(o, static_cast<float>(kMomentRadius * u), 0.f, static_cast<float>(2 * kPi), 1.0f * uf,
                    tint(kLinkageColour, 0.30)));
        add(gl::segment(offset(o, 0, -(kMomentRadius - 4) * u), offset(o, 0, -(kMomentRadius + 4) * u), 1.2f * uf,
                        tint(kLinkageColour, 0.6)));
    }

    // Every ground pivot: a triangle under it on a hatched base (a ground point that only gives a guide its
    // line is no pivot: it is not drawn).
    for (const NamedPoint& p : s.points) {
        if (!s.is_ground_pivot(p)) continue;
        const gl::Point o = px(p.positions.front());
        add(gl::triangle(o, offset(o, 9 * u, 15 * u), offset(o, -9 * u, 15 * u), rgba(kPartFill), 1.2f * uf,
                         rgba(kLinkageColour)));
        add(gl::segment(offset(o, -14 * u, 15.6 * u), offset(o, 14 * u, 15.6 * u), 1.4 * u, rgba(kLinkageColour)));
        for (int k = -2; k <= 2; ++k)
            add(gl::segment(offset(o, 6 * k * u + 3 * u, 16 * u), offset(o, 6 * k * u - 2 * u, 22 * u), 0.9 * u,
                            rgba(kLinkageColour)));
    }
}

// The links, the slider, the equimomental triangles, the centres of mass and the loads at frame k.
void AnimationScene::add_mechanism(gl::ShapeList& shapes, int panel, int frame) const {
    const Solution& s = solution_;
    const DesignSolution& d = design(panel);
    const DesignPose pose = this->pose(panel, frame);
    const gl::Bounds clip = clip_box(panel);
    const double u = unit_;
    const float uf = static_cast<float>(u);
    const Colour& colour = this->colour(panel);
    const bool balanced = panel == kBalancedPanel;
    auto add = [&](gl::Shape shape) {
        shape.clip = clip;
        shapes.push_back(shape);
    };
    auto px = [&](const Vector2d& w) { return to_pixel(panel, w); };
    const double block_half_length = kBlockHalfLength * u, block_half_height = kBlockHalfHeight * u;

    // Links: bars between their joints, with an arm out to their centre of mass where it lies off the bar
    // (the balanced crank's counterweight); the slider's block.
    std::vector<Vector2d> link_centres(s.links.size(), Vector2d::Zero());
    std::vector<int> link_masses(s.links.size(), 0);
    for (std::size_t t = 0; t < d.point_masses.size(); ++t) {
        const auto l = static_cast<std::size_t>(d.point_masses[t].link);
        link_centres[l] += pose.point_masses[t];
        ++link_masses[l];
    }
    for (std::size_t l = 0; l < s.links.size(); ++l)
        if (link_masses[l] > 0) link_centres[l] /= link_masses[l];
    for (std::size_t l = 0; l < s.links.size(); ++l) {
        const Link& link = s.links[l];
        if (link.joints.size() != 2) continue;
        const Vector2d a = pose.points[static_cast<std::size_t>(s.point_index(link.joints[0]))];
        const Vector2d b = pose.points[static_cast<std::size_t>(s.point_index(link.joints[1]))];
        add(gl::segment(px(a), px(b), 9 * u, rgba(kLinkFill)));
        if (link_masses[l] == 3) {
            const Vector2d axis = b - a;
            const double along = std::clamp(axis.dot(link_centres[l] - a) / axis.squaredNorm(), 0.0, 1.0);
            const Vector2d foot = a + along * axis;
            const Vector2d axis_foot = a + axis * (axis.dot(link_centres[l] - a) / axis.squaredNorm());
            if ((axis_foot - foot).norm() * scale_ > 1.0) add(gl::segment(px(foot), px(axis_foot), 5 * u, rgba(kLinkFill)));
            if ((link_centres[l] - axis_foot).norm() * scale_ > 1.0)
                add(gl::segment(px(axis_foot), px(link_centres[l]), 5 * u, rgba(kLinkFill)));
        }
    }
    // Each link with three or more points: a plate under its bars, the convex hull of its points.
    for (const Plate& plate : plates_at(s, pose.points)) {
        const std::vector<Vector2d>& outline = plate.outline;
        for (std::size_t k = 1; k + 1 < outline.size(); ++k)
            add(gl::triangle(px(outline[0]), px(outline[k]), px(outline[k + 1]), rgba(kPlateColour)));
        for (std::size_t k = 0; k < outline.size(); ++k)
            add(gl::segment(px(outline[k]), px(outline[(k + 1) % outline.size()]), 9 * u, rgba(kLinkFill)));
    }
    // A slot in a moving link along the block's travel, then a block on every slide.
    for (const Guide& g : s.guides) {
        const GuideLine line = guide_line(s, g, pose.points);
        const double angle = -std::atan2(line.direction.y(), line.direction.x());  // image frame
        if (!g.fixed()) {
            const SlotRange range = slot_range(s, g);
            const Vector2d middle = line.point + 0.5 * (range.lo + range.hi) * line.direction;
            add(gl::box(px(middle), static_cast<float>(0.5 * (range.hi - range.lo) * scale_ + block_half_length),
                        static_cast<float>(block_half_height), static_cast<float>(angle), 0.f, kWhite, 1.2f * uf,
                        rgba(kLinkageColour)));
        }
        add(gl::box(px(block_point(s, g, pose.points)), static_cast<float>(block_half_length),
                    static_cast<float>(block_half_height), static_cast<float>(angle), 1.5f * uf, rgba(kPartFill), 1.2f * uf,
                    rgba(kLinkageColour)));
    }

    // Each designed link's equimomental triangle: a light fill, its edges (dashed for the initial design,
    // as the figures draw it), its circumscribed circle of radius r, faint.
    const gl::Rgba edge = rgba(colour);
    const float dash_on = balanced ? 0.f : static_cast<float>(7 * u), dash_off = balanced ? 0.f : static_cast<float>(4 * u);
    for (std::size_t l = 0; l < s.links.size(); ++l) {
        if (link_masses[l] != 3) continue;
        std::vector<gl::Point> corners;
        for (std::size_t t = 0; t < d.point_masses.size(); ++t)
            if (d.point_masses[t].link == static_cast<int>(l)) corners.push_back(px(pose.point_masses[t]));
        add(gl::triangle(corners[0], corners[1], corners[2], rgba(colour, 0.10)));
        for (int k = 0; k < 3; ++k)
            add(gl::segment(corners[static_cast<std::size_t>(k)], corners[static_cast<std::size_t>((k + 1) % 3)], 1.8f * uf,
                            edge, dash_on, dash_off));
    }
    // The joints, then the point masses over them: a vertex can sit on a joint, and the slider's mass sits
    // on C.
    for (std::size_t k = 0; k < s.points.size(); ++k)
        add(gl::disc(px(pose.points[k]), 4.0f * uf, kWhite, 1.4f * uf, rgba(kLinkageColour)));
    // The discs at the vertices (and the slider's mass at C): area proportional to mass; open for the
    // initial design, filled for the balanced one, as in the figures.
    for (std::size_t t = 0; t < d.point_masses.size(); ++t)
        add(gl::disc(px(pose.point_masses[t]), disc_radius(d.point_masses[t].mass), balanced ? edge : kWhite, 1.6f * uf,
                     edge));
    for (std::size_t l = 0; l < s.links.size(); ++l)
        if (link_masses[l] == 3) add(gl::quartered_disc(px(link_centres[l]), 5.0f * uf, edge, kWhite, 1.2f * uf));

    // The whole mechanism's centre of mass, larger than the links'.
    add(gl::quartered_disc(px(pose.centre_of_mass), 8.0f * uf, edge, kWhite, 1.6f * uf));

    // The loads on the base, reduced to the origin as the strip plots them: the moment as an arc with a head
    // (counter-clockwise in the world is clockwise in the image's y-down frame, hence the minus), the force as
    // an arrow.
    const gl::Point o = px(Vector2d::Zero());
    const double head = 13 * u, head_half_width = 6 * u;
    const double sweep = -pose.moment * moment_scale_;
    const double radius = kMomentRadius * u;
    if (std::abs(sweep) * radius > head + 2 * u) {
        const double direction = sweep > 0 ? 1.0 : -1.0;
        const double start = -0.5 * kPi;  // the arc starts straight above the origin
        const double body = sweep - direction * head / radius;
        add(gl::arc(o, static_cast<float>(radius), static_cast<float>(start), static_cast<float>(body), 3.0f * uf, kLoadColour));
        const double end = start + body;
        const gl::Point base = offset(o, radius * std::cos(end), radius * std::sin(end));
        const double tx = -std::sin(end) * direction, ty = std::cos(end) * direction;  // along the travel
        add(gl::triangle(offset(base, tx * head, ty * head), offset(base, -ty * head_half_width, tx * head_half_width),
                         offset(base, ty * head_half_width, -tx * head_half_width), kLoadColour));
    }
    const double length = pose.force.norm() * force_scale_;
    if (length > head + 2 * u) {
        const double ux = pose.force.x() / pose.force.norm(), uy = -pose.force.y() / pose.force.norm();  // image frame
        const gl::Point tip = offset(o, ux * length, uy * length);
        const gl::Point base = offset(o, ux * (length - head), uy * (length - head));
        add(gl::segment(o, base, 3.2f * uf, kLoadColour));
        add(gl::triangle(tip, offset(base, -uy * head_half_width, ux * head_half_width),
                         offset(base, uy * head_half_width, -ux * head_half_width), kLoadColour));
    }
}

}  // namespace equibal::render
