// Any planar linkage given as data as an instance of the linkage model: its links are the bodies, its
// points the model's points, and Davies' network comes from the joint graph: a revolute pair wherever a
// point is named by two bodies (k - 1 pairs where k bodies meet: a compound hinge), a prismatic pair per
// slide (from the carrying body, the ground or a link, to its block), and the motor on the driver.

#include <algorithm>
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

// Pi1 and Pi2 follow the last moving link: a block's speed and acceleration along its line over x omega and
// x omega^2, or a link's angular velocity and acceleration over omega and omega^2. Pi3 is the angular
// acceleration over omega^2 of the first designed link after the driver. For the slider-crank these are the
// slider's and the coupler's, for the four-bar the rocker's and the coupler's (the paper's groups).
int output_link(const PlanarLinkage& l) { return static_cast<int>(l.links.size()) - 1; }
int second_link(const PlanarLinkage& l) {
    for (std::size_t i = 0; i < l.links.size(); ++i)
        if (static_cast<int>(i) != l.driver && l.links[i].designed()) return static_cast<int>(i);
    return l.driver;
}

LinkageWords words_of(const Mechanism& mechanism) {
    const PlanarLinkage& l = planar_of(mechanism);
    const PlanarLink& driver = l.links[static_cast<std::size_t>(l.driver)];
    std::string description = "A planar linkage of " + std::to_string(l.links.size()) + " moving links: the " +
                              driver.name + " " + points_run(l, driver) + ", driven at constant speed by a motor at $" +
                              point_name(l, driver.points[0]) + "$";
    for (std::size_t i = 0; i < l.links.size(); ++i) {
        if (static_cast<int>(i) == l.driver) continue;
        const PlanarLink& link = l.links[i];
        description += i + 1 == l.links.size() ? " and " : ", ";
        description += (link.points.size() >= 3 ? "the plate " : link.designed() ? "the link " : "the block ") +
                       link.name + " " + points_run(l, link);
    }
    description += "; " + std::to_string(planar_revolute_pairs(l)) + " revolute pairs and " +
                   std::to_string(l.slides.size()) + (l.slides.size() == 1 ? " slide." : " slides.");
    for (const PlanarSlide& s : l.slides) {
        const PlanarLink& block = l.links[static_cast<std::size_t>(s.block)];
        description += " The " + block.name + " slides along " +
                       (s.along == kGroundBody ? std::string("a guide fixed to the ground")
                                               : "the " + l.links[static_cast<std::size_t>(s.along)].name + "'s line $" +
                                                     point_name(l, s.line[0]) + point_name(l, s.line[1]) + "$") + ".";
    }
    std::vector<std::string> coordinates;
    for (const PlanarPoint& p : l.points)
        if (!p.ground) coordinates.insert(coordinates.end(), {"x_" + p.name, "y_" + p.name});
    const std::string x = point_name(l, l.reference_points[0]) + point_name(l, l.reference_points[1]);
    const int out = output_link(l), second = second_link(l);
    const PlanarLink& output = l.links[static_cast<std::size_t>(out)];
    const bool block = !output.designed();
    std::vector<std::string> groups = {
        block ? "the " + output.name + "'s velocity along its line over x omega" : "the " + output.name + "'s angular velocity over omega",
        block ? "the " + output.name + "'s acceleration along its line over x omega^2"
              : "the " + output.name + "'s angular acceleration over omega^2",
        "the " + l.links[static_cast<std::size_t>(second)].name + "'s angular acceleration over omega^2"};
    return {description,
            coordinates,
            "each link's rigidity (its length, its further points fixed in its frame), each block on its line keeping "
            "the line's direction, the " + driver.name + " at the crank angle",
            "the distance $" + x + "$",
            {point_name(l, l.reference_points[0]), point_name(l, l.reference_points[1])},
            groups};
}

// A link's angular velocity and acceleration from its first two points (a constant distance d):
// omega = (d x d') / |d|^2, alpha = (d x d'') / |d|^2.
std::pair<double, double> turning(const PlanarMotionState& m, const PlanarLink& link) {
    const auto i = static_cast<std::size_t>(link.points[0]), k = static_cast<std::size_t>(link.points[1]);
    const Vector2d d = m.position[k] - m.position[i];
    return {cross(d, m.velocity[k] - m.velocity[i]) / d.squaredNorm(),
            cross(d, m.acceleration[k] - m.acceleration[i]) / d.squaredNorm()};
}

// A block's speed and acceleration along its line, relative to the line's carrier: the derivatives of
// s = u . (P - L0), u = E / |E| with E = E1 - E0 of constant length, L0 the line's point.
std::pair<double, double> sliding(const PlanarMotionState& m, const PlanarLinkage& l, int slide) {
    const PlanarSlide& s = l.slides[static_cast<std::size_t>(slide)];
    const auto P = static_cast<std::size_t>(l.links[static_cast<std::size_t>(s.block)].points[0]);
    if (s.along == kGroundBody) return {s.line_direction.dot(m.velocity[P]), s.line_direction.dot(m.acceleration[P])};
    const auto e0 = static_cast<std::size_t>(s.line[0]), e1 = static_cast<std::size_t>(s.line[1]);
    const Vector2d E = m.position[e1] - m.position[e0], dE = m.velocity[e1] - m.velocity[e0],
                   ddE = m.acceleration[e1] - m.acceleration[e0];
    const Vector2d w = m.position[P] - m.position[e0], dw = m.velocity[P] - m.velocity[e0],
                   ddw = m.acceleration[P] - m.acceleration[e0];
    const double length = E.norm();
    return {(dE.dot(w) + E.dot(dw)) / length, (ddE.dot(w) + 2.0 * dE.dot(dw) + E.dot(ddw)) / length};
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
    const int out = output_link(l), second = second_link(l);
    const int out_slide = l.slide_of_block(out);
    for (const PlanarMotionState& m : motion) {
        data.position.insert(data.position.end(), m.position.begin(), m.position.end());
        data.velocity.insert(data.velocity.end(), m.velocity.begin(), m.velocity.end());
        data.acceleration.insert(data.acceleration.end(), m.acceleration.begin(), m.acceleration.end());
        data.direction.insert(data.direction.end(), m.direction.begin(), m.direction.end());
        const double x = (m.position[static_cast<std::size_t>(model.characteristic_points[1])] -
                          m.position[static_cast<std::size_t>(model.characteristic_points[0])]).norm();
        data.characteristic_length.push_back(x);
        const double alpha = turning(m, l.links[static_cast<std::size_t>(second)]).second;
        if (out_slide >= 0 && !l.links[static_cast<std::size_t>(out)].designed()) {
            const auto [speed, acceleration] = sliding(m, l, out_slide);
            data.kinematic_groups.push_back({speed / (x * w), acceleration / (x * w * w), alpha / (w * w), 0.0, 0.0});
        } else {
            const auto [speed, acceleration] = turning(m, l.links[static_cast<std::size_t>(out)]);
            data.kinematic_groups.push_back({speed / w, acceleration / (w * w), alpha / (w * w), 0.0, 0.0});
        }
    }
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
            longest = std::max(longest, body.length);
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
    model.kinematics = planar_kinematics;
    model.parameters = parameters_of;
    model.words = words_of;
    return model;
}

}  // namespace equibal
