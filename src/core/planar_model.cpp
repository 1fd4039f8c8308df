// Any planar linkage given as data as an instance of the linkage model: its links are the bodies, its
// points the model's points, and Davies' network comes from the joint graph: a revolute pair wherever a
// point is named by two bodies (k - 1 pairs where k bodies meet: a compound hinge), a prismatic pair per
// slide (from the carrying body, the ground or a link, to its block), and the motor on the driver.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "model.hpp"

namespace equibal {

namespace {

const PlanarLinkage& planar_of(const Mechanism& mechanism) { return mechanism.planar(); }

std::string point_name(const PlanarLinkage& l, int p) { return l.points[static_cast<std::size_t>(p)].name; }

// The bodies that name point p, the ground first (body 0), then the links in order (body i + 1).
std::vector<int> bodies_at(const PlanarLinkage& l, int p) {
    std::vector<int> bodies;
    if (l.points[static_cast<std::size_t>(p)].ground) bodies.push_back(0);
    for (std::size_t i = 0; i < l.links.size(); ++i)
        if (std::find(l.links[i].points.begin(), l.links[i].points.end(), p) != l.links[i].points.end())
            bodies.push_back(static_cast<int>(i) + 1);
    return bodies;
}

std::vector<Parameter> parameters_of(const Mechanism& mechanism) {
    const PlanarLinkage& l = planar_of(mechanism);
    std::vector<Parameter> rows;
    for (const PlanarPoint& p : l.points)
        rows.push_back({"point_" + p.name + "_m", p.name, std::string(p.ground ? "ground point " : "point ") + p.name +
                                                            " at the drawn pose", "m", {p.position.x(), p.position.y()}});
    for (const PlanarLink& link : l.links) {
        if (!link.designed()) continue;
        const double length = (l.points[static_cast<std::size_t>(link.points[1])].position -
                               l.points[static_cast<std::size_t>(link.points[0])].position).norm();
        rows.push_back({link.name + "_length_m", "l_" + link.name, link.name + " length (its first two points)", "m",
                        {length}, true});
    }
    for (Parameter& p : speed_parameters(mechanism)) rows.push_back(std::move(p));
    for (const PlanarLink& link : l.links)
        rows.push_back({link.name + "_mass_kg", "m_" + link.name, link.name + " mass", "kg", {link.mass}});
    for (Parameter& p : total_mass_and_triangle_parameters(mechanism)) rows.push_back(std::move(p));
    return rows;
}

// The symbols of a link's points as one formula run: "$OAB$".
std::string points_run(const PlanarLinkage& l, const PlanarLink& link) {
    std::string run = "$";
    for (int p : link.points) run += point_name(l, p);
    return run + "$";
}

// "no slide", "one slide", "7 revolute pairs".
std::string counted(std::size_t n, const std::string& noun) {
    return n == 0 ? "no " + noun : n == 1 ? "one " + noun : std::to_string(n) + " " + noun + "s";
}

// An angle in degrees with one decimal, "48.3 degrees" (core writes no locale-dependent text).
std::string degrees(double radians) {
    const long tenths = std::lround(radians * 1800.0 / std::numbers::pi);
    return std::to_string(tenths / 10) + "." + std::to_string(tenths % 10) + " degrees";
}

// A moving link's place in the linkage, from its joints and its motion over the turn: a block on its line;
// a link pivoted to the ground, a crank when it turns fully and a rocker with its swing otherwise (a plate
// when it has three or more points); a coupler, or a coupler plate, between moving links.
std::string link_words(const LinkageModel& model, const KinematicData& data, int i) {
    const PlanarLinkage& l = model.planar;
    const PlanarLink& link = l.links[static_cast<std::size_t>(i)];
    const std::string named = "the " + link.name + " " + points_run(l, link);
    const bool plate = link.points.size() >= 3;
    if (const int slide = l.slide_of_block(i); slide >= 0) {
        const PlanarSlide& s = l.slides[static_cast<std::size_t>(slide)];
        const std::string line = s.line[0] >= 0 ? " $" + point_name(l, s.line[0]) + point_name(l, s.line[1]) + "$" : "";
        return named + ", sliding " +
               (s.along == kGroundBody ? "on a guide fixed to the ground along" + (line.empty() ? " its line" : line)
                                       : "in the " + l.links[static_cast<std::size_t>(s.along)].name + "'s slot along" + line);
    }
    const auto pivot = std::find_if(link.points.begin(), link.points.end(),
                                    [&](int p) { return l.points[static_cast<std::size_t>(p)].ground; });
    if (pivot == link.points.end()) return named + (plate ? ", a coupler plate" : ", a coupler");
    const GroundPivotMotion motion = ground_pivot_motion(model, data, i + 1);
    return named + (plate ? ", a plate" : "") + " pivoted to the ground at $" + point_name(l, *pivot) + "$, " +
           (motion.turns_fully ? "a crank that turns fully" : "a rocker swinging through " + degrees(motion.swing));
}

LinkageWords words_of(const LinkageModel& model, const KinematicData& data) {
    const PlanarLinkage& l = model.planar;
    const PlanarLink& driver = l.links[static_cast<std::size_t>(l.driver)];
    std::string description = "A planar linkage of " + counted(l.links.size(), "moving link") + ", " +
                              counted(static_cast<std::size_t>(planar_revolute_pairs(l)), "revolute pair") + " and " +
                              counted(l.slides.size(), "slide") + ": the " + driver.name + " " + points_run(l, driver) + ", driven at constant speed by a motor at $" +
                              point_name(l, driver.points[0]) + "$";
    for (int i = 0; i < static_cast<int>(l.links.size()); ++i)
        if (i != l.driver) description += "; " + link_words(model, data, i);
    description += ".";
    std::vector<std::string> coordinates;
    for (const PlanarPoint& p : l.points)
        if (!p.ground) coordinates.insert(coordinates.end(), {"x_" + p.name, "y_" + p.name});
    const std::string x = point_name(l, l.reference_points[0]) + point_name(l, l.reference_points[1]);
    return {description,
            coordinates,
            "each link's rigidity (its length, its further points fixed in its frame), " +
                std::string(l.slides.empty() ? "" : l.slides.size() == 1 ? "the block on its line keeping the line's direction, "
                                                                         : "each block on its line keeping the line's direction, ") +
                "the " + driver.name + " at the crank angle",
            "the distance $" + x + "$",
            {point_name(l, l.reference_points[0]), point_name(l, l.reference_points[1])},
            {}};  // Pi1..Pi3 in words: describe() says them as the full set's members they are
}

// Which of the full set are Pi1, Pi2 and Pi3: Pi1 and Pi2 follow the last moving link but the driver (a block's sliding
// along its line, or a link's turning), Pi3 is the angular acceleration of the first designed link after the
// driver. For the slider-crank these are the slider's and the coupler's, for the four-bar the rocker's and
// the coupler's: the paper's groups.
std::array<int, 3> paper_groups_of(const LinkageModel& model) {
    using Kind = KinematicGroupModel::Kind;
    const int driver = model.planar.driver + 1;
    int last = static_cast<int>(model.bodies.size()) - 1;
    if (last == driver) --last;  // a driver listed last turns at omega: the link before it (none: a lone crank)
    if (last < 1) return {-1, -1, -1};
    int second = -1;
    for (int body = 1; body <= last && second < 0; ++body)
        if (body != driver && model.bodies[static_cast<std::size_t>(body)].designed()) second = body;
    const bool block = !model.bodies[static_cast<std::size_t>(last)].designed();
    auto member = [&](int body, Kind kind) {
        const auto& set = model.kinematic_groups;
        const auto at = std::find_if(set.begin(), set.end(), [&](const KinematicGroupModel& g) { return g.body == body && g.kind == kind; });
        return at == set.end() ? -1 : static_cast<int>(at - set.begin());
    };
    return {member(last, block ? Kind::VelocityAlongLine : Kind::AngularVelocity),
            member(last, block ? Kind::AccelerationAlongLine : Kind::AngularAcceleration),
            member(second, Kind::AngularAcceleration)};
}

}  // namespace

KinematicData planar_kinematics(const LinkageModel& model, int states) {
    const PlanarLinkage& l = model.planar;
    std::vector<double> angles(static_cast<std::size_t>(states));
    for (int j = 0; j < states; ++j) angles[static_cast<std::size_t>(j)] = 2.0 * std::numbers::pi * j / (states - 1);
    const std::vector<PlanarMotionState> motion = planar_sweep(l, angles, model.omega);
    const double w = model.omega;
    const auto points = l.points.size();
    KinematicData data;
    data.omega = w;
    data.point_count = static_cast<int>(points);
    data.slide_count = static_cast<int>(l.slides.size());
    data.crank_angle = angles;
    for (const PlanarMotionState& m : motion) {
        data.position.insert(data.position.end(), m.position.begin(), m.position.end());
        data.velocity.insert(data.velocity.end(), m.velocity.begin(), m.velocity.end());
        data.acceleration.insert(data.acceleration.end(), m.acceleration.begin(), m.acceleration.end());
        data.direction.insert(data.direction.end(), m.direction.begin(), m.direction.end());
        const double x = (m.position[static_cast<std::size_t>(model.characteristic_points[1])] -
                          m.position[static_cast<std::size_t>(model.characteristic_points[0])]).norm();
        data.characteristic_length.push_back(x);
    }
    data.kinematic_groups.reserve(motion.size());
    for (int j = 0; j < data.size(); ++j) data.kinematic_groups.push_back(paper_kinematic_groups(model, data, j));
    return data;
}

LinkageModel planar_linkage_model(const PlanarLinkage& l, const Mechanism& mechanism) {
    LinkageModel model;
    model.kind = "planar linkage";
    for (const PlanarPoint& p : l.points) model.points.push_back({p.name, p.ground});
    model.bodies.push_back({"ground", 0.0, {}, 0.0, -1, ""});
    int block = 0;
    double longest = 0.0;
    for (const PlanarLink& link : l.links) {
        BodyModel body{link.name, link.mass, link.points, 0.0, -1, ""};
        if (link.designed()) {
            body.length = (l.points[static_cast<std::size_t>(link.points[1])].position -
                           l.points[static_cast<std::size_t>(link.points[0])].position).norm();
            body.design_block = block;
            body.length_symbol = "l_" + link.name;
            block += 3;
            if (body.length > longest) {  // the longest link: what the optimiser measures in
                longest = body.length;
                model.design_length_name = link.name + " length";
            }
        }
        model.bodies.push_back(std::move(body));
    }

    std::vector<Coupling> couplings;
    for (std::size_t p = 0; p < l.points.size(); ++p) {
        const std::vector<int> bodies = bodies_at(l, static_cast<int>(p));
        // A compound hinge: the first body (the ground, or the first link) paired with each other one.
        for (std::size_t k = 1; k < bodies.size(); ++k) {
            const std::string name = bodies.size() == 2 ? l.points[p].name
                                                        : l.points[p].name + "_" + model.bodies[static_cast<std::size_t>(bodies[k])].name;
            couplings.push_back({name, CouplingKind::Revolute, bodies[0], bodies[k], static_cast<int>(p)});
        }
    }
    model.slides_on_ground = true;
    for (std::size_t s = 0; s < l.slides.size(); ++s) {
        const PlanarSlide& slide = l.slides[s];
        const int carrier = slide.along == kGroundBody ? 0 : slide.along + 1;
        const int block_body = slide.block + 1;
        const int at = l.links[static_cast<std::size_t>(slide.block)].points[0];
        couplings.push_back({slide.name, CouplingKind::Prismatic, carrier, block_body, at, static_cast<int>(s)});
        const Vector2d point = slide.along == kGroundBody ? slide.line_point : l.points[static_cast<std::size_t>(slide.line[0])].position;
        const Vector2d direction =
            slide.along == kGroundBody
                ? slide.line_direction
                : Vector2d((l.points[static_cast<std::size_t>(slide.line[1])].position - point).normalized());
        GuideModel guide;
        guide.name = slide.name;
        guide.body = block_body;
        guide.point = point;
        guide.direction = direction;
        guide.carrier = carrier;
        guide.line_points = slide.line;
        model.guides.push_back(guide);
        model.directions.push_back(direction);
        if (carrier != 0) model.slides_on_ground = false;
    }
    couplings.push_back({l.motor_name, CouplingKind::Couple, 0, l.driver + 1});
    model.network = CouplingNetwork(static_cast<int>(model.bodies.size()), std::move(couplings));
    model.motor_unknown = model.network.first_unknown(model.network.coupling_index(l.motor_name));
    model.characteristic_points = l.reference_points;
    model.design_length = longest;
    model.design = design_variables(model);
    model.omega = mechanism.omega();
    model.total_mass = mechanism.total_mass();
    model.triangle_orientation = mechanism.triangle_orientation;
    model.mechanism = mechanism;
    model.planar = l;
    model.kinematic_groups = kinematic_group_set(model);
    model.paper_groups = paper_groups_of(model);
    model.kinematics = planar_kinematics;
    model.parameters = parameters_of;
    model.words = words_of;
    return model;
}

}  // namespace equibal
