// Every mark the linkage is drawn with, held to the number it stands for, for every example in examples/ (a
// new linkage's file gets these tests with no new test code: they loop over the description's links,
// points, point masses, joints and guides).
//
// - mechanism.* and centre_of_mass.*: read back from the SVG's elements (the circles, quartered markers and
//   triangles Cairo wrote), mapped to metres with the axes the plot layer's recorder reports.
// - The animation's frames: read back from the scene's primitives (the GL shapes of every frame).
//
// The expected places come from the solution's geometry alone, not from the code that placed the marks: a
// designed link's centre of mass from its joints and its (xC, yC) of z in the link's frame, its three point
// masses at distance r (its z) from there, 120 degrees apart, each m/3; a point-mass link's mass at its
// joint; the mechanism's centre of mass as the links' mass-weighted mean. The drawn discs are matched one to
// one with the solution's point masses, and their areas are in proportion to the masses.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <cairo.h>
#include <catch2/catch.hpp>

#include "examples.hpp"
#include "render/animation/animation_scene.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/handles.hpp"
#include "render/plot/plot.hpp"

using namespace equibal;
using namespace equibal::render;
using equibal::test::solved_examples;

namespace {

// ---------------------------------------------------------------------------------------------------------
// The solution's geometry, from its points and design vectors alone.

struct LinkPlace {
    int link = -1;
    Vector2d centre;      // its centre of mass [m]
    double radius = 0.0;  // of its point masses about the centre [m]; 0 for a point-mass link
    double mass = 0.0;    // [kg]
    bool designed = false;
};

// Every link with mass at state j of design d: a designed link's centre from its joints and its (r, xC, yC)
// of z (xC along joints[0] -> joints[1], yC to its left), a point-mass link's at its one joint.
std::vector<LinkPlace> link_places(const Solution& s, const DesignSolution& d, std::size_t j) {
    std::vector<LinkPlace> places;
    for (std::size_t l = 0; l < s.links.size(); ++l) {
        const Link& link = s.links[l];
        LinkPlace place;
        place.link = static_cast<int>(l);
        place.mass = link.mass;
        if (link.design_block >= 0) {
            double r = 0, xC = 0, yC = 0;
            for (std::size_t i = 0; i < s.design.size(); ++i) {
                if (s.design[i].link != link.name) continue;
                const double value = d.z[i];
                switch (s.design[i].quantity) {
                    case DesignVariable::Quantity::Radius: r = value; break;
                    case DesignVariable::Quantity::CentreX: xC = value; break;
                    case DesignVariable::Quantity::CentreY: yC = value; break;
                }
            }
            const Vector2d a = s.point(link.joints.at(0)).positions[j], b = s.point(link.joints.at(1)).positions[j];
            const Vector2d x = (b - a).normalized();
            place.centre = a + xC * x + yC * rotate90(x);
            place.radius = r;
            place.designed = true;
        } else {
            if (link.mass <= 0.0) continue;  // no mass, nothing drawn (the paper's slider)
            place.centre = s.point(link.joints.at(0)).positions[j];
        }
        places.push_back(place);
    }
    return places;
}

Vector2d mechanism_centre(const std::vector<LinkPlace>& places) {
    Vector2d sum = Vector2d::Zero();
    double mass = 0.0;
    for (const LinkPlace& p : places) sum += p.mass * p.centre, mass += p.mass;
    return sum / mass;
}

// The solution's point masses are the geometry's: a designed link's three of m/3 at distance r from its
// centre, 120 degrees apart; a point-mass link's one of its mass at its joint. (What the marks are then
// matched with.)
void check_point_masses_are_the_geometry(const Solution& s, const DesignSolution& d, std::size_t j) {
    const double length = std::max_element(s.links.begin(), s.links.end(), [](const Link& a, const Link& b) {
                              return a.length < b.length;
                          })->length;
    for (const LinkPlace& place : link_places(s, d, j)) {
        INFO("link " << s.links[static_cast<std::size_t>(place.link)].name);
        std::vector<Vector2d> at;
        for (const PointMassTrack& t : d.point_masses)
            if (t.link == place.link) {
                at.push_back(t.positions[j]);
                CHECK(t.mass == Approx(place.mass / (place.designed ? 3.0 : 1.0)).epsilon(1e-12));
            }
        REQUIRE(at.size() == (place.designed ? 3u : 1u));
        Vector2d mean = Vector2d::Zero();
        for (const Vector2d& p : at) mean += p / static_cast<double>(at.size());
        CHECK((mean - place.centre).norm() <= 1e-9 * length);
        for (std::size_t k = 0; k < at.size(); ++k) {
            CHECK((at[k] - place.centre).norm() == Approx(place.radius).margin(1e-9 * length));
            if (at.size() == 3)  // an equilateral triangle: each side r sqrt(3)
                CHECK((at[k] - at[(k + 1) % 3]).norm() == Approx(std::sqrt(3.0) * place.radius).margin(1e-9 * length));
        }
    }
    for (const PointMassTrack& t : d.point_masses) CHECK(t.link >= 0);
}

bool same_colour(const Colour& a, const Colour& b, double tolerance = 1e-4) {
    return std::fabs(a.r - b.r) <= tolerance && std::fabs(a.g - b.g) <= tolerance && std::fabs(a.b - b.b) <= tolerance;
}

// ---------------------------------------------------------------------------------------------------------
// Figures: what the SVG holds.

// ---------------------------------------------------------------------------------------------------------
// Plates, slots and blocks: what they must be, from the points alone.

Vector2d mean_of(const std::vector<Vector2d>& points) {
    Vector2d sum = Vector2d::Zero();
    for (const Vector2d& p : points) sum += p;
    return sum / static_cast<double>(points.size());
}

// p inside the convex polygon `corners` (either orientation), or within `tolerance` of its edges.
bool inside_convex(const std::vector<Vector2d>& corners, const Vector2d& p, double tolerance) {
    bool left = true, right = true;
    for (std::size_t k = 0; k < corners.size(); ++k) {
        const Vector2d& a = corners[k];
        const Vector2d edge = corners[(k + 1) % corners.size()] - a;
        const double side = cross(edge, p - a) / edge.norm();  // signed distance from the edge's line
        left = left && side >= -tolerance;
        right = right && side <= tolerance;
    }
    return left || right;
}

// Every vertex at one of `points`, and every one of `points` inside or on the outline: the convex hull of
// the points, whatever order they come in.
bool is_hull_of(const std::vector<Vector2d>& outline, const std::vector<Vector2d>& points, double tolerance) {
    if (outline.size() < 3) return false;
    for (const Vector2d& v : outline)
        if (std::none_of(points.begin(), points.end(), [&](const Vector2d& p) { return (p - v).norm() < tolerance; }))
            return false;
    return std::all_of(points.begin(), points.end(), [&](const Vector2d& p) { return inside_convex(outline, p, tolerance); });
}

// The line a guide runs along at state j: fixed, or through its carrier's two points (first to second).
struct LineAt {
    Vector2d point, direction;
};
LineAt guide_line_at(const Solution& s, const Guide& g, std::size_t j) {
    if (g.fixed()) return {g.point, g.direction.normalized()};
    REQUIRE(g.line_points.size() == 2);
    const Link& carrier = s.links[static_cast<std::size_t>(s.link_index(g.carrier))];
    for (const std::string& name : g.line_points)  // the line's points are the carrier's
        REQUIRE(std::find(carrier.joints.begin(), carrier.joints.end(), name) != carrier.joints.end());
    const Vector2d a = s.point(g.line_points[0]).positions[j], b = s.point(g.line_points[1]).positions[j];
    return {a, (b - a).normalized()};
}
Vector2d block_at(const Solution& s, const Guide& g, std::size_t j) {
    return s.point(s.links[static_cast<std::size_t>(s.link_index(g.link))].joints.at(0)).positions[j];
}

// |sin| of the angle between two directions: 0 when parallel either way.
double off_parallel(const Vector2d& a, const Vector2d& b) { return std::fabs(cross(a.normalized(), b.normalized())); }

int moving_guides(const Solution& s) {
    return static_cast<int>(std::count_if(s.guides.begin(), s.guides.end(), [](const Guide& g) { return !g.fixed(); }));
}

// A ground pivot: a fixed point that some link names among its joints. A fixed point no link names (a planar
// file's guide points G1, G2) only gives a guide its line and must not be drawn as a pivot.
bool pivoted(const Solution& s, const NamedPoint& q) {
    return q.fixed && std::any_of(s.links.begin(), s.links.end(), [&](const Link& l) {
               return std::find(l.joints.begin(), l.joints.end(), q.name) != l.joints.end();
           });
}

// How many of the points (the ground pivots only, when asked) are where q is at state j: points that coincide
// (the paper's planar file puts a slide line's point on the crank pivot) are drawn ring over ring.
int coincident(const Solution& s, const NamedPoint& q, std::size_t j, bool pivots_only) {
    return static_cast<int>(std::count_if(s.points.begin(), s.points.end(), [&](const NamedPoint& p) {
        return (!pivots_only || pivoted(s, p)) && (p.positions[j] - q.positions[j]).norm() < 1e-12;
    }));
}

const Colour kBlockColour{0.9, 0.9, 0.9};  // the blocks' grey, in the figures and the frames

// A filled or stroked element of the SVG's page, reduced to what a reader sees: a circle, a centre-of-mass
// marker (a ring and its two filled quarters), a triangle, or something else.
struct SvgMark {
    enum class Kind { Circle, Marker, Triangle, Polygon, Other } kind = Kind::Other;
    std::optional<Colour> fill, stroke;
    double stroke_width = 0.0;           // [pt]
    Vector2d centre = Vector2d::Zero();  // [pt] of a circle or marker
    double radius = 0.0;                 // [pt]
    std::vector<Vector2d> vertices;      // of a triangle or a polygon of four or more corners [pt]
    std::string d;                       // the path data, to pair a fill with its stroke
};

std::optional<Colour> svg_colour(const std::string& style, const std::string& key) {
    const std::regex pattern("(^|;)\\s*" + key + ":(none|rgb\\(([-0-9.]+)%,([-0-9.]+)%,([-0-9.]+)%\\))");
    std::smatch m;
    if (!std::regex_search(style, m, pattern) || m[2] == "none") return std::nullopt;
    return Colour{std::stod(m[3]) / 100, std::stod(m[4]) / 100, std::stod(m[5]) / 100};
}

struct Subpath {
    std::string ops;                // the commands after its move: "CCCC", "LL", "LC"
    std::vector<Vector2d> ends;     // the move's point, then each command's end point
    bool closed = false;
};

std::vector<Subpath> subpaths_of(const std::string& d) {
    std::vector<Subpath> out;
    const char* c = d.c_str();
    char op = 0;
    auto number = [&c]() { char* end = nullptr; const double v = std::strtod(c, &end); c = end; return v; };
    auto point = [&]() { const double x = number(); const double y = number(); return Vector2d(x, y); };
    while (*c != '\0') {
        if (*c == ' ') { ++c; continue; }
        if (std::isalpha(static_cast<unsigned char>(*c))) op = *c++;
        if (op == 'M') {
            out.push_back({"", {point()}, false});
        } else if (op == 'L') {
            out.back().ops += 'L', out.back().ends.push_back(point());
        } else if (op == 'C') {
            point(), point();
            out.back().ops += 'C', out.back().ends.push_back(point());
        } else if (op == 'Z') {
            out.back().closed = true;
            op = 0;
        } else {
            FAIL("unexpected path data: " << d);
        }
    }
    out.erase(std::remove_if(out.begin(), out.end(), [](const Subpath& s) { return s.ops.empty(); }), out.end());
    return out;
}

Vector2d circumcentre(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
    const double d = 2 * cross(b - a, c - a);
    const double ab = (b - a).squaredNorm(), ac = (c - a).squaredNorm();
    return a + Vector2d((c - a).y() * ab - (b - a).y() * ac, (b - a).x() * ac - (c - a).x() * ab) / d;
}

SvgMark mark_of(const std::string& style, const std::string& d) {
    SvgMark m;
    m.fill = svg_colour(style, "fill");
    m.stroke = svg_colour(style, "stroke");
    std::smatch width;
    if (std::regex_search(style, width, std::regex("(^|;)\\s*stroke-width:([-0-9.e]+)"))) m.stroke_width = std::stod(width[2]);
    m.d = d;
    const std::vector<Subpath> parts = subpaths_of(d);
    if (parts.size() == 1 && parts[0].ops.find_first_not_of('C') == std::string::npos && parts[0].ops.size() >= 2 &&
        (parts[0].ends.front() - parts[0].ends.back()).norm() < 1e-4) {
        const std::vector<Vector2d>& e = parts[0].ends;
        // A small circle is two half arcs: its centre halfway between their ends.
        m.centre = e.size() == 3 ? 0.5 * (e[0] + e[1]) : circumcentre(e[0], e[1], e[2]);
        m.radius = (e[0] - m.centre).norm();
        bool round = true;
        for (const Vector2d& p : e) round = round && std::fabs((p - m.centre).norm() - m.radius) < 1e-3;
        if (round) m.kind = SvgMark::Kind::Circle;
    } else if (parts.size() == 1 && parts[0].ops == "LL") {
        m.kind = SvgMark::Kind::Triangle;
        m.vertices = parts[0].ends;
    } else if (parts.size() == 1 && parts[0].closed && parts[0].ops.size() >= 3 &&
               parts[0].ops.find_first_not_of('L') == std::string::npos) {
        m.kind = SvgMark::Kind::Polygon;
        m.vertices = parts[0].ends;
        if ((m.vertices.front() - m.vertices.back()).norm() < 1e-4) m.vertices.pop_back();  // closed by a line back
    } else if (!parts.empty()) {
        // A marker's quarters: sectors from its centre, each a line out and an arc back.
        bool sectors = true;
        for (const Subpath& p : parts)
            sectors = sectors && p.ops.size() >= 2 && p.ops[0] == 'L' && p.ops.find('L', 1) == std::string::npos &&
                      (p.ends.front() - parts[0].ends.front()).norm() < 1e-4;
        if (sectors) m.kind = SvgMark::Kind::Marker, m.centre = parts[0].ends.front();
    }
    return m;
}

// The page's marks in drawing order. Cairo writes a filled and stroked path either as one element or as a
// fill followed by the same path stroked (then inside a clip group): those two are one mark. A circle
// followed by sectors about its centre is a centre-of-mass marker, in the sectors' colour.
std::vector<SvgMark> svg_marks(const std::string& svg) {
    const std::size_t body = svg.find("</defs>");
    REQUIRE(body != std::string::npos);
    const std::string page = svg.substr(body);
    // Everything on the page is in the figure's user space [pt]: no element is transformed.
    REQUIRE(page.find("transform") == std::string::npos);
    static const std::regex path(R"re(<path style="([^"]*)" d="([^"]*)"/>)re");
    std::vector<SvgMark> marks;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), path); it != std::sregex_iterator(); ++it) {
        SvgMark m = mark_of((*it)[1], (*it)[2]);
        if (!marks.empty() && !m.fill && m.stroke && !marks.back().stroke && marks.back().d == m.d) {
            marks.back().stroke = m.stroke;
            marks.back().stroke_width = m.stroke_width;
            continue;
        }
        if (!marks.empty() && m.kind == SvgMark::Kind::Marker && marks.back().kind == SvgMark::Kind::Circle &&
            (marks.back().centre - m.centre).norm() < 1e-3) {
            marks.back().kind = SvgMark::Kind::Marker;
            marks.back().fill = m.fill;  // the marker's colour is its quarters'
            continue;
        }
        marks.push_back(std::move(m));
    }
    return marks;
}

struct DrawnFigure {
    DrawnPlot plot;
    std::vector<SvgMark> marks;  // inside the axes and outside every legend
};

DrawnFigure draw_figure(const Solution& s, const std::string& name, const FigureOptions& options) {
    for (const Figure& f : solution_figures(s, options)) {
        if (f.name != name) continue;
        PlotRecorder recorder;
        const std::string svg = svg_bytes(f);
        REQUIRE(recorder.plots().size() == 1);
        DrawnFigure drawn{recorder.plots()[0], {}};
        auto inside = [](const Rect& r, const Vector2d& p) {
            return p.x() >= r.x && p.x() <= r.right() && p.y() >= r.y && p.y() <= r.bottom();
        };
        for (SvgMark& m : svg_marks(svg)) {
            Vector2d at = m.kind == SvgMark::Kind::Triangle ? m.vertices[0] : m.centre;
            if (m.kind == SvgMark::Kind::Polygon) at = mean_of(m.vertices);
            bool in_legend = false;
            for (const DrawnLegend& l : recorder.legends()) in_legend = in_legend || inside(l.box, at);
            if (inside(drawn.plot.frame.box, at) && !in_legend) drawn.marks.push_back(std::move(m));
        }
        return drawn;
    }
    FAIL("no figure " << name);
    return {};
}

// The state the figure's note says it draws: "linkage at φ = 60°".
std::size_t drawn_state(const Solution& s, const DrawnPlot& p) {
    REQUIRE_FALSE(p.notes.empty());
    std::smatch m;
    REQUIRE(std::regex_search(p.notes[0], m, std::regex("linkage at .* = ([0-9.]+)")));
    const double angle = std::stod(m[1]);
    for (std::size_t j = 0; j < s.crank_angle_deg.size(); ++j)
        if (std::fabs(s.crank_angle_deg[j] - angle) < 1e-9) return j;
    FAIL("no state at " << angle << " degrees");
    return 0;
}

Vector2d on_page(const Frame& f, const Vector2d& world) { return {f.px(world.x()), f.py(world.y())}; }

// Half a pixel of the 300 dpi PNG [pt].
constexpr double kHalfPixel = 0.5 * 72.0 / 300.0;

// Every joint a ring where its point is, every ground pivot on a triangle whose apex is the pivot.
void check_joints(const Solution& s, const DrawnFigure& drawn, std::size_t j) {
    const Frame& f = drawn.plot.frame;
    for (const NamedPoint& q : s.points) {
        INFO("joint " << q.name);
        const Vector2d at = on_page(f, q.positions[j]);
        int rings = 0, triangles = 0;
        for (const SvgMark& m : drawn.marks) {
            if (m.kind == SvgMark::Kind::Circle && m.stroke && same_colour(*m.stroke, kLinkageColour) && m.fill &&
                same_colour(*m.fill, kBackgroundColour) && (m.centre - at).norm() < kHalfPixel)
                ++rings;
            if (m.kind == SvgMark::Kind::Triangle && m.stroke && same_colour(*m.stroke, kLinkageColour) &&
                (m.vertices[0] - at).norm() < kHalfPixel)
                ++triangles;
        }
        CHECK(rings == coincident(s, q, j, false));
        CHECK(triangles == coincident(s, q, j, true));  // a triangle for each ground pivot here, none else
    }
}

// Each link with three or more points a plate: its points' convex hull, filled light. Each slide a block
// centred on its block's point with a side along its line; each slide on a moving link a slot: a rectangle
// along the carrier's line at this pose (centred on it, its long sides parallel to it) holding the block's
// point, open (white) and outlined.
void check_parts(const Solution& s, const DrawnFigure& drawn, std::size_t j) {
    const Frame& f = drawn.plot.frame;
    std::vector<const SvgMark*> plates, blocks, slots;
    for (const SvgMark& m : drawn.marks) {
        if (m.vertices.empty() || !m.fill) continue;
        if (same_colour(*m.fill, kPlateColour)) plates.push_back(&m);
        if (m.kind == SvgMark::Kind::Polygon && m.vertices.size() == 4 && m.stroke && same_colour(*m.stroke, kLinkageColour)) {
            if (same_colour(*m.fill, kBlockColour)) blocks.push_back(&m);
            if (same_colour(*m.fill, kBackgroundColour)) slots.push_back(&m);
        }
    }
    int plate_links = 0;
    for (const Link& link : s.links) {
        if (link.joints.size() < 3) continue;
        ++plate_links;
        INFO("the plate of " << link.name);
        std::vector<Vector2d> points;
        for (const std::string& name : link.joints) points.push_back(on_page(f, s.point(name).positions[j]));
        CHECK(std::count_if(plates.begin(), plates.end(), [&](const SvgMark* m) { return is_hull_of(m->vertices, points, kHalfPixel); }) == 1);
    }
    CHECK(plates.size() == static_cast<std::size_t>(plate_links));
    CHECK(blocks.size() == s.guides.size());
    CHECK(slots.size() == static_cast<std::size_t>(moving_guides(s)));
    for (const Guide& g : s.guides) {
        INFO("slide " << g.name);
        const LineAt line = guide_line_at(s, g, j);
        const Vector2d block = on_page(f, block_at(s, g, j));
        const Vector2d along = on_page(f, line.point + line.direction) - on_page(f, line.point);
        auto sides_along = [&](const SvgMark* m) {  // two opposite sides parallel to the line, to the SVG's digits
            auto parallel = [&](const Vector2d& side) { return std::fabs(cross(side, along.normalized())) < kHalfPixel; };
            return parallel(m->vertices[1] - m->vertices[0]) || parallel(m->vertices[2] - m->vertices[1]);
        };
        CHECK(std::count_if(blocks.begin(), blocks.end(), [&](const SvgMark* m) {
                  return (mean_of(m->vertices) - block).norm() < kHalfPixel && sides_along(m);
              }) == 1);
        if (g.fixed()) continue;
        const Vector2d on_line = on_page(f, line.point);
        CHECK(std::count_if(slots.begin(), slots.end(), [&](const SvgMark* m) {
                  return std::fabs(cross(along.normalized(), mean_of(m->vertices) - on_line)) < kHalfPixel && sides_along(m) &&
                         inside_convex(m->vertices, block, 0.0);
              }) == 1);
    }
    // No disc hides a block: a point mass's disc (a circle of neither the linkage's grey, which rings the
    // joints) whose centre falls on a block lies inside it, its stroke clear of the block's outline.
    for (const SvgMark* b : blocks)
        for (const SvgMark& m : drawn.marks) {
            if (m.kind != SvgMark::Kind::Circle || !m.stroke || same_colour(*m.stroke, kLinkageColour) ||
                !inside_convex(b->vertices, m.centre, 0.0))
                continue;
            INFO("a disc of radius " << m.radius << " pt at (" << m.centre.x() << ", " << m.centre.y() << ") pt on a block");
            const double reach = m.radius + 0.5 * m.stroke_width + 0.5 * b->stroke_width;
            CHECK(m.stroke_width > 0.0);
            CHECK(b->stroke_width > 0.0);
            CHECK(inside_convex(b->vertices, m.centre, -reach));
        }
}

struct DesignStyle {
    const DesignSolution* design;
    Colour colour;
    bool filled;  // its point masses filled (balanced) or open (initial)
};
std::vector<DesignStyle> design_styles(const Solution& s) {
    return {{&s.initial, kInitialColour, false}, {&s.balanced, kBalancedColour, true}};
}

bool is_disc_of(const SvgMark& m, const DesignStyle& style) {
    return m.kind == SvgMark::Kind::Circle && m.stroke && same_colour(*m.stroke, style.colour) && m.fill &&
           same_colour(*m.fill, style.filled ? style.colour : kBackgroundColour);
}
bool is_marker_of(const SvgMark& m, const Colour& colour) {
    return m.kind == SvgMark::Kind::Marker && m.fill && same_colour(*m.fill, colour);
}

// Runs `check(solution, drawn, state)` on figure `name` of every example, drawn at two poses.
template <class Check>
void at_every_example_and_two_poses(const std::string& name, Check check) {
    for (const auto& example : solved_examples()) {
        for (double pose : {60.0, 215.0}) {
            INFO(example.file << " at " << pose << " degrees");
            FigureOptions options;
            options.pose_deg = pose;
            const DrawnFigure drawn = draw_figure(example.solution, name, options);
            const std::size_t j = drawn_state(example.solution, drawn.plot);
            CHECK(std::fabs(example.solution.crank_angle_deg[j] - pose) <= 0.5);
            check_joints(example.solution, drawn, j);
            check_parts(example.solution, drawn, j);
            check(example.solution, drawn, j);
        }
    }
}

}  // namespace

TEST_CASE("figures' marks: every point mass, link centre of mass, joint and ground pivot of mechanism.* where "
          "the geometry puts it, disc areas in proportion to mass, for every example",
          "[figures][marks]") {
    at_every_example_and_two_poses("mechanism", [](const Solution& s, const DrawnFigure& drawn, std::size_t j) {
        const Frame& f = drawn.plot.frame;
        std::vector<double> area_per_kg;  // radius^2 / mass of every disc
        for (const DesignStyle& style : design_styles(s)) {
            INFO(style.design->label);
            const DesignSolution& d = *style.design;
            check_point_masses_are_the_geometry(s, d, j);
            // Each point mass has its own disc where it is, and there are no others.
            std::vector<const SvgMark*> discs;
            for (const SvgMark& m : drawn.marks)
                if (is_disc_of(m, style)) discs.push_back(&m);
            CHECK(discs.size() == d.point_masses.size());
            std::vector<bool> used(discs.size(), false);
            for (const PointMassTrack& t : d.point_masses) {
                const Vector2d at = on_page(f, t.positions[j]);
                std::size_t found = discs.size();
                for (std::size_t k = 0; k < discs.size() && found == discs.size(); ++k)
                    if (!used[k] && (discs[k]->centre - at).norm() < kHalfPixel) found = k;
                INFO("a point mass of " << s.links[static_cast<std::size_t>(t.link)].name << " at (" << at.x() << ", "
                                        << at.y() << ") pt");
                REQUIRE(found < discs.size());
                used[found] = true;
                area_per_kg.push_back(discs[found]->radius * discs[found]->radius / t.mass);
            }
            // Each designed link's centre of mass marked where its (xC, yC) puts it.
            std::vector<const SvgMark*> markers;
            for (const SvgMark& m : drawn.marks)
                if (is_marker_of(m, style.colour)) markers.push_back(&m);
            int designed = 0;
            for (const LinkPlace& place : link_places(s, d, j)) {
                if (!place.designed) continue;
                ++designed;
                INFO("centre of mass of " << s.links[static_cast<std::size_t>(place.link)].name);
                const Vector2d at = on_page(f, place.centre);
                CHECK(std::count_if(markers.begin(), markers.end(), [&](const SvgMark* m) {
                          return (m->centre - at).norm() < kHalfPixel;
                      }) >= 1);
            }
            CHECK(markers.size() == static_cast<std::size_t>(designed));
        }
        // Disc area in proportion to mass, the same proportion for every disc of both designs: radius /
        // sqrt(mass) the same to 1 % (a few hundredths of a point; the radii are read off the ends of
        // Cairo's Bezier arcs).
        REQUIRE_FALSE(area_per_kg.empty());
        const auto [least, most] = std::minmax_element(area_per_kg.begin(), area_per_kg.end());
        CHECK(std::sqrt(*most / *least) - 1.0 < 0.01);
        REQUIRE(drawn.plot.notes.size() >= 1);
        CHECK(drawn.plot.notes[0].find("disc area \u221D mass") != std::string::npos);
    });
}

TEST_CASE("figures' marks: the notes of mechanism.* cover no joint, no link and no point mass, for every example",
          "[figures][marks]") {
    at_every_example_and_two_poses("mechanism", [](const Solution& s, const DrawnFigure& drawn, std::size_t j) {
        const Frame& f = drawn.plot.frame;
        REQUIRE_FALSE(drawn.plot.notes.empty());
        const Rect& box = drawn.plot.notes_box;
        // Inside the axes (a six-bar's one line of four lengths ran over the y tick labels).
        CHECK(box.x >= f.box.x);
        CHECK(box.right() <= f.box.right());
        auto covered = [&](const Vector2d& world) {
            const Vector2d p = on_page(f, world);
            return p.x() > box.x && p.x() < box.right() && p.y() > box.y && p.y() < box.bottom();
        };
        for (const NamedPoint& p : s.points) {
            INFO("joint " << p.name);
            CHECK_FALSE(covered(p.positions[j]));
        }
        // Each link's outline through its joints, in steps of 1/50 of each side.
        for (const Link& link : s.links) {
            const std::size_t n = link.joints.size();
            for (std::size_t k = 0; k + 1 < n || (n > 2 && k < n); ++k) {
                const Vector2d a = s.point(link.joints[k]).positions[j], b = s.point(link.joints[(k + 1) % n]).positions[j];
                for (int step = 0; step <= 50; ++step) {
                    INFO("link " << link.name << ", side " << k << ", step " << step);
                    CHECK_FALSE(covered(a + (b - a) * (step / 50.0)));
                }
            }
        }
        for (const DesignSolution* d : {&s.initial, &s.balanced})
            for (const PointMassTrack& t : d->point_masses) CHECK_FALSE(covered(t.positions[j]));
    });
}

TEST_CASE("figures' marks: the mechanism's centre of mass of centre_of_mass.* where the links' masses put it, "
          "over the linkage's joints and pivots, for every example",
          "[figures][marks]") {
    at_every_example_and_two_poses("centre_of_mass", [](const Solution& s, const DrawnFigure& drawn, std::size_t j) {
        for (const DesignStyle& style : design_styles(s)) {
            INFO(style.design->label);
            const Vector2d at = on_page(drawn.plot.frame, mechanism_centre(link_places(s, *style.design, j)));
            std::vector<const SvgMark*> markers;
            for (const SvgMark& m : drawn.marks)
                if (is_marker_of(m, style.colour)) markers.push_back(&m);
            REQUIRE(markers.size() == 1);
            CHECK((markers[0]->centre - at).norm() < kHalfPixel);
        }
    });
}

namespace {

// ---------------------------------------------------------------------------------------------------------
// The animation: the scene's primitives.

bool same_rgba(const gl::Rgba& a, const Colour& b) {
    return std::fabs(a.r - b.r) < 1e-6 && std::fabs(a.g - b.g) < 1e-6 && std::fabs(a.b - b.b) < 1e-6 && a.a == 1.0f;
}
Vector2d xy(const gl::Point& p) { return {p.x, p.y}; }

// The shapes a panel drew: those cut to its box.
std::vector<gl::Shape> panel_shapes(const gl::ShapeList& shapes, const PixelBox& box) {
    std::vector<gl::Shape> out;
    for (const gl::Shape& s : shapes)
        if (std::fabs(s.clip.x0 - box.x) < 0.01 && std::fabs(s.clip.x1 - box.right()) < 0.01 &&
            std::fabs(s.clip.y0 - box.y) < 0.01 && std::fabs(s.clip.y1 - box.bottom()) < 0.01)
            out.push_back(s);
    return out;
}

// The state frame k shows, when one falls on its crank angle.
std::optional<std::size_t> state_of_frame(const Solution& s, const AnimationScene& scene, int k) {
    for (std::size_t j = 0; j < s.crank_angle_deg.size(); ++j)
        if (std::fabs(s.crank_angle_deg[j] - scene.crank_angle_deg(k)) < 1e-9) return j;
    return std::nullopt;
}

constexpr double kPixel = 1.0;  // [px] the tolerance of a place in a frame

// A box's corners [px].
std::vector<Vector2d> box_corners(const gl::Shape& g) {
    const Vector2d u(std::cos(g.angle), std::sin(g.angle)), n(-u.y(), u.x());
    std::vector<Vector2d> corners;
    for (const auto& [a, b] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}})
        corners.push_back(xy(g.a) + a * g.b.x * u + b * g.b.y * n);
    return corners;
}

// As check_parts for the figures, in a frame's shapes: each link with three or more points a plate of
// light triangles that covers its points with corners only at them; a block on every slide, centred on
// its block's point, along its line; a slot (an open box) along each moving carrier's line at this state,
// holding the block's point.
template <class ToPixel>
void check_frame_parts(const Solution& s, const std::vector<gl::Shape>& shapes, ToPixel px, std::size_t j) {
    std::vector<const gl::Shape*> plate_triangles, blocks, slots;
    for (const gl::Shape& g : shapes) {
        if (g.kind == gl::ShapeKind::triangle && same_rgba(g.fill, kPlateColour)) plate_triangles.push_back(&g);
        if (g.kind == gl::ShapeKind::box && same_rgba(g.outline, kLinkageColour)) {
            if (same_rgba(g.fill, kBlockColour)) blocks.push_back(&g);
            if (same_rgba(g.fill, kBackgroundColour)) slots.push_back(&g);
        }
    }
    std::size_t plate_links = 0, claimed = 0;
    for (const Link& link : s.links) {
        if (link.joints.size() < 3) continue;
        ++plate_links;
        INFO("the plate of " << link.name);
        std::vector<Vector2d> points;
        for (const std::string& name : link.joints) points.push_back(px(s.point(name).positions[j]));
        auto at_a_point = [&](const gl::Point& v) {
            return std::any_of(points.begin(), points.end(), [&](const Vector2d& p) { return (p - xy(v)).norm() < kPixel; });
        };
        std::vector<const gl::Shape*> own;
        for (const gl::Shape* t : plate_triangles)
            if (at_a_point(t->a) && at_a_point(t->b) && at_a_point(t->c)) own.push_back(t);
        REQUIRE_FALSE(own.empty());
        claimed += own.size();
        for (const Vector2d& p : points)
            CHECK(std::any_of(own.begin(), own.end(), [&](const gl::Shape* t) {
                return inside_convex({xy(t->a), xy(t->b), xy(t->c)}, p, kPixel);
            }));
    }
    CHECK(claimed == plate_triangles.size());
    if (plate_links == 0) CHECK(plate_triangles.empty());
    CHECK(blocks.size() == s.guides.size());
    CHECK(slots.size() == static_cast<std::size_t>(moving_guides(s)));
    for (const Guide& g : s.guides) {
        INFO("slide " << g.name);
        const LineAt line = guide_line_at(s, g, j);
        const Vector2d block = px(block_at(s, g, j));
        const Vector2d along = px(line.point + line.direction) - px(line.point);
        auto is_along = [&](const gl::Shape* b) { return off_parallel(Vector2d(std::cos(b->angle), std::sin(b->angle)), along) < 1e-5; };
        CHECK(std::count_if(blocks.begin(), blocks.end(), [&](const gl::Shape* b) {
                  return (xy(b->a) - block).norm() < kPixel && is_along(b);
              }) == 1);
        if (g.fixed()) continue;
        const Vector2d on_line = px(line.point);
        CHECK(std::count_if(slots.begin(), slots.end(), [&](const gl::Shape* b) {
                  return std::fabs(cross(along.normalized(), xy(b->a) - on_line)) < kPixel && is_along(b) &&
                         inside_convex(box_corners(*b), block, 0.0);
              }) == 1);
    }
}

}  // namespace

TEST_CASE("frames' marks: every point mass, centre of mass, joint and ground pivot where the geometry puts it "
          "in every frame, disc areas in proportion to mass, for every example",
          "[animation][marks]") {
    for (const auto& example : solved_examples()) {
        INFO(example.file);
        const Solution& s = example.solution;
        const AnimationScene scene(s, 72, 1280, 720);
        int frames_checked = 0;
        for (int panel : {kInitialPanel, kBalancedPanel}) {
            const std::vector<gl::Shape> background = panel_shapes(scene.background_shapes(), scene.panel(panel));
            for (const NamedPoint& q : s.points) {
                if (!q.fixed) continue;
                INFO("ground point " << q.name << ", panel " << panel);
                const Vector2d at = xy(scene.to_pixel(panel, q.positions[0]));
                CHECK(std::count_if(background.begin(), background.end(), [&](const gl::Shape& g) {
                          return g.kind == gl::ShapeKind::triangle && same_rgba(g.outline, kLinkageColour) &&
                                 (xy(g.a) - at).norm() < kPixel;
                      }) == coincident(s, q, 0, true));
            }
        }
        for (int k = 0; k < scene.frames(); ++k) {
            const std::optional<std::size_t> state = state_of_frame(s, scene, k);
            if (!state) continue;
            ++frames_checked;
            const std::size_t j = *state;
            const gl::ShapeList all = scene.shapes(k);
            for (int panel : {kInitialPanel, kBalancedPanel}) {
                INFO("frame " << k << " (" << s.crank_angle_deg[j] << " degrees), panel " << panel);
                const DesignSolution& d = panel == kInitialPanel ? s.initial : s.balanced;
                const Colour& colour = panel == kInitialPanel ? kInitialColour : kBalancedColour;
                const std::vector<gl::Shape> shapes = panel_shapes(all, scene.panel(panel));
                auto px = [&](const Vector2d& world) { return xy(scene.to_pixel(panel, world)); };
                // Joints: a white disc ringed in the linkage's grey at every point.
                for (const NamedPoint& q : s.points)
                    CHECK(std::count_if(shapes.begin(), shapes.end(), [&](const gl::Shape& g) {
                              return g.kind == gl::ShapeKind::disc && same_rgba(g.outline, kLinkageColour) &&
                                     same_rgba(g.fill, kBackgroundColour) && (xy(g.a) - px(q.positions[j])).norm() < kPixel;
                          }) == coincident(s, q, j, false));
                check_frame_parts(s, shapes, px, j);
                // Point masses: one disc each, where it is, open (initial) or filled (balanced).
                check_point_masses_are_the_geometry(s, d, j);
                std::vector<const gl::Shape*> discs;
                for (const gl::Shape& g : shapes)
                    if (g.kind == gl::ShapeKind::disc && same_rgba(g.outline, colour) &&
                        same_rgba(g.fill, panel == kBalancedPanel ? colour : kBackgroundColour))
                        discs.push_back(&g);
                CHECK(discs.size() == d.point_masses.size());
                std::vector<bool> used(discs.size(), false);
                std::vector<double> area_per_kg;
                for (const PointMassTrack& t : d.point_masses) {
                    std::size_t found = discs.size();
                    for (std::size_t i = 0; i < discs.size() && found == discs.size(); ++i)
                        if (!used[i] && (xy(discs[i]->a) - px(t.positions[j])).norm() < kPixel) found = i;
                    INFO("a point mass of " << s.links[static_cast<std::size_t>(t.link)].name);
                    REQUIRE(found < discs.size());
                    used[found] = true;
                    area_per_kg.push_back(discs[found]->radius * discs[found]->radius / t.mass);
                    // At the scale the scene states for a mass.
                    CHECK(discs[found]->radius == Approx(scene.disc_radius(t.mass)).epsilon(1e-5));
                }
                const auto [least, most] = std::minmax_element(area_per_kg.begin(), area_per_kg.end());
                CHECK(*most / *least - 1.0 < 1e-4);
                // Centres of mass: each designed link's, and the mechanism's, larger than theirs.
                const std::vector<LinkPlace> places = link_places(s, d, j);
                std::vector<const gl::Shape*> markers;
                for (const gl::Shape& g : shapes)
                    if (g.kind == gl::ShapeKind::quartered_disc && same_rgba(g.fill, colour)) markers.push_back(&g);
                auto marker_at = [&](const Vector2d& world) -> const gl::Shape* {
                    for (const gl::Shape* g : markers)
                        if ((xy(g->a) - px(world)).norm() < kPixel) return g;
                    return nullptr;
                };
                const gl::Shape* whole = marker_at(mechanism_centre(places));
                REQUIRE(whole != nullptr);
                std::size_t designed = 0;
                for (const LinkPlace& place : places) {
                    if (!place.designed) continue;
                    ++designed;
                    INFO("centre of mass of " << s.links[static_cast<std::size_t>(place.link)].name);
                    const gl::Shape* marker = marker_at(place.centre);
                    REQUIRE(marker != nullptr);
                    CHECK(marker->radius < whole->radius);
                }
                CHECK(markers.size() == designed + 1);
            }
        }
        CHECK(frames_checked >= scene.frames() / 2);
    }
}

namespace {

// Examples moved away from the origin: every point (and a ground line's point) shifted by `by`. The linkage and
// its motion are the same; its shaking moment about the origin, the strip's tau_sh, is not the one about its
// crank pivot.
std::vector<equibal::test::SolvedExample> shifted_examples(const Vector2d& by) {
    std::vector<equibal::test::SolvedExample> out;
    for (const std::string file : {"paper.toml", "four_bar.toml", "shaper.toml", "watt_six_bar.toml"}) {
        Problem problem = io::read_problem(std::string(EQUIBAL_SOURCE_DIR "/examples/") + file);
        Mechanism& m = problem.mechanism;
        if (m.is_planar()) {
            for (PlanarPoint& p : m.planar().points) p.position += by;
            for (PlanarSlide& slide : m.planar().slides)
                if (slide.along == kGroundBody) slide.line_point += by;
        } else if (m.is_four_bar()) {
            m.four_bar().crank_pivot += by, m.four_bar().rocker_pivot += by;
        } else {
            m.slider_crank().crank_pivot += by, m.slider_crank().slider_line_point += by;
        }
        const PreparedProblem prepared = prepare(problem);
        out.push_back({file + " shifted", describe(prepared, balance(prepared, problem.settings.nu))});
    }
    return out;
}

}  // namespace

TEST_CASE("frames' loads: the moment's arc about the origin turns counter-clockwise for tau_sh > 0 and sweeps the "
          "stated scale times the solution's tau_sh, the force's arrow is F_sh at the stated scale, both designs, "
          "every example and examples moved off the origin",
          "[animation][marks]") {
    std::vector<equibal::test::SolvedExample> examples = solved_examples();
    const std::vector<equibal::test::SolvedExample> shifted = shifted_examples(Vector2d(0.45, -0.3));
    examples.insert(examples.end(), shifted.begin(), shifted.end());
    int moved_pivots = 0;
    for (const auto& example : examples) {
        INFO(example.file);
        const Solution& s = example.solution;
        const AnimationScene scene(s, 72, 1280, 720);
        const Vector2d origin = Vector2d::Zero();
        // The moment about the crank pivot differs from tau_sh by more than a drawn pixel of the arc somewhere?
        const Vector2d pivot = s.points[static_cast<std::size_t>(scene.pivot())].positions[0];
        double largest_difference = 0.0;
        for (const Screw& w : s.initial.shaking) largest_difference = std::max(largest_difference, std::fabs(cross(pivot, Vector2d(w[1], w[2]))));
        if (largest_difference * scene.moment_scale() * 30 * scene.unit() > 10 * kPixel) ++moved_pivots;
        // The dial: a full circle about the origin, inside both panels.
        for (int panel : {kInitialPanel, kBalancedPanel}) {
            const PixelBox& box = scene.panel(panel);
            const Vector2d o = xy(scene.to_pixel(panel, origin));
            const std::vector<gl::Shape> background = panel_shapes(scene.background_shapes(), box);
            const auto dial = std::find_if(background.begin(), background.end(), [&](const gl::Shape& g) {
                return g.kind == gl::ShapeKind::arc && std::fabs(g.sweep) > 6.28 && (xy(g.a) - o).norm() < kPixel;
            });
            REQUIRE(dial != background.end());
            CHECK(o.x() - dial->radius >= box.x);
            CHECK(o.x() + dial->radius <= box.right());
            CHECK(o.y() - dial->radius >= box.y);
            CHECK(o.y() + dial->radius <= box.bottom());
        }
        int counter_clockwise[2] = {0, 0}, clockwise[2] = {0, 0};
        for (int k = 0; k < scene.frames(); ++k) {
            const std::optional<std::size_t> state = state_of_frame(s, scene, k);
            if (!state) continue;
            const gl::ShapeList all = scene.shapes(k);
            for (int panel : {kInitialPanel, kBalancedPanel}) {
                INFO("frame " << k << ", panel " << panel);
                const DesignSolution& d = panel == kInitialPanel ? s.initial : s.balanced;
                const Screw& w = d.shaking[*state];
                const Vector2d force(w[1], w[2]);
                const double tau = w[0];  // tau_sh, about the origin, as Fig. 3 and the strip plot it
                CHECK(scene.pose(panel, k).moment == Approx(tau).margin(1e-12 * scene.largest_moment()));
                const std::vector<gl::Shape> shapes = panel_shapes(all, scene.panel(panel));
                const Vector2d o = xy(scene.to_pixel(panel, origin));
                std::vector<const gl::Shape*> arcs, heads, shafts;
                for (const gl::Shape& g : shapes) {
                    if (!same_rgba(g.fill, kTextColour)) continue;
                    if (g.kind == gl::ShapeKind::arc) arcs.push_back(&g);
                    if (g.kind == gl::ShapeKind::triangle) heads.push_back(&g);
                    if (g.kind == gl::ShapeKind::segment) shafts.push_back(&g);
                }
                auto head_on = [&](const Vector2d& base) -> const gl::Shape* {
                    for (const gl::Shape* h : heads)
                        if ((0.5 * (xy(h->b) + xy(h->c)) - base).norm() < kPixel) return h;
                    return nullptr;
                };
                // The moment: an arc about the origin from straight above it, and its head.
                const double sweep = tau * scene.moment_scale();  // [rad], counter-clockwise in the world
                REQUIRE(arcs.size() <= 1);
                if (std::fabs(sweep) > 1.0) CHECK(arcs.size() == 1);  // a long arc is drawn
                if (arcs.size() == 1) {
                    const gl::Shape& arc = *arcs[0];
                    CHECK((xy(arc.a) - o).norm() < kPixel);
                    CHECK(arc.angle == Approx(-0.5 * std::numbers::pi).margin(1e-6));
                    const double end_angle = arc.angle + arc.sweep;
                    const Vector2d end = o + arc.radius * Vector2d(std::cos(end_angle), std::sin(end_angle));
                    const gl::Shape* head = head_on(end);
                    REQUIRE(head != nullptr);
                    // Which way it turns in the world (y up): the head leads the arc's end.
                    const Vector2d to_end = end - o, lead = xy(head->a) - end;
                    const double turn = -cross(to_end, lead);  // the image's y points down
                    if (tau > 0) ++counter_clockwise[panel];
                    else ++clockwise[panel];
                    CHECK((turn > 0) == (tau > 0));
                    // Its whole sweep, the head's length included, is the stated scale times tau.
                    const double head_length = lead.norm();
                    const double drawn = -(arc.sweep + (arc.sweep < 0 ? -1 : 1) * head_length / arc.radius);
                    CHECK(drawn == Approx(sweep).margin(kPixel / arc.radius));
                }
                // The force: a shaft from the origin and a head whose tip is F_sh at the stated scale.
                const Vector2d tip = o + scene.force_scale() * Vector2d(force.x(), -force.y());
                const gl::Shape* shaft = nullptr;
                for (const gl::Shape* g : shafts)
                    if ((xy(g->a) - o).norm() < kPixel) shaft = g;
                if ((tip - o).norm() > 30 * scene.unit()) REQUIRE(shaft != nullptr);
                if (shaft != nullptr) {
                    const gl::Shape* head = head_on(xy(shaft->b));
                    REQUIRE(head != nullptr);
                    CHECK((xy(head->a) - tip).norm() < kPixel);
                }
            }
        }
        // Both turns occur in the initial design of every example.
        CHECK(counter_clockwise[kInitialPanel] > 0);
        CHECK(clockwise[kInitialPanel] > 0);
    }
    // The moved examples are the ones where the pivot's moment is not tau_sh.
    CHECK(moved_pivots >= static_cast<int>(shifted.size()));
}

TEST_CASE("joint_loads.*: a joint's name with an underscore (a slide P_ram, a compound hinge B_coupler) set as "
          "the point with the rest as subscript, no raw underscore in any label, every example",
          "[figures][marks]") {
    // Every underscore in a label opens a subscript: "_{".
    auto raw_underscore = [](const std::string& label) {
        for (std::size_t i = 0; i < label.size(); ++i)
            if (label[i] == '_' && (i + 1 == label.size() || label[i + 1] != '{')) return true;
        return false;
    };
    int subscripted = 0;
    for (const auto& example : solved_examples()) {
        INFO(example.file);
        const Solution& s = example.solution;
        for (const Figure& f : solution_figures(s, FigureOptions{})) {
            if (f.name != "joint_loads") continue;
            PlotRecorder recorder;
            svg_bytes(f);
            std::vector<std::string> labels;
            for (const DrawnPlot& p : recorder.plots()) {
                INFO(p.panel_label << " / " << p.y_label);
                CHECK_FALSE(raw_underscore(p.panel_label));
                CHECK_FALSE(raw_underscore(p.y_label));
                labels.push_back(p.y_label);
            }
            for (const JointInfo& j : s.joints) {
                const std::size_t underscore = j.name.find('_');
                if (j.kind == "motor" || underscore == std::string::npos) continue;
                const std::string set = j.name.substr(0, underscore) + "_{" + j.name.substr(underscore + 1) + "}";
                INFO("joint " << j.name);
                CHECK(std::count_if(labels.begin(), labels.end(), [&](const std::string& l) {
                          return l.find(" " + set + " ") != std::string::npos;
                      }) == 1);
                ++subscripted;
            }
        }
    }
    CHECK(subscripted >= 3);  // the shaper's two slides, the paper's planar file's slide
}

TEST_CASE("joint_loads.*: every panel of every example as tall as the presets' (the grid grows by rows, its panels "
          "do not shrink with the joint count)",
          "[figures][marks]") {
    double lowest = 1e300, tallest = 0.0;
    for (const auto& example : solved_examples()) {
        for (const Figure& f : solution_figures(example.solution, FigureOptions{})) {
            if (f.name != "joint_loads") continue;
            PlotRecorder recorder;
            svg_bytes(f);
            REQUIRE(recorder.plots().size() >= 3);
            for (const DrawnPlot& p : recorder.plots()) {
                INFO(example.file);
                lowest = std::min(lowest, p.frame.box.height);
                tallest = std::max(tallest, p.frame.box.height);
            }
        }
    }
    REQUIRE(tallest > 0.0);
    CHECK(tallest / lowest < 1.05);
}
