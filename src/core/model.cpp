#include "model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace equibal {

KinematicData kinematics(const LinkageModel& model, int states) { return model.kinematics(model, states); }

std::vector<KinematicGroupModel> kinematic_group_set(const LinkageModel& model) {
    using Kind = KinematicGroupModel::Kind;
    const int driver = model.planar.driver + 1;
    std::vector<KinematicGroupModel> set;
    for (int body = 1; body < static_cast<int>(model.bodies.size()); ++body) {
        if (body != driver && model.bodies[static_cast<std::size_t>(body)].points.size() >= 2)
            set.insert(set.end(), {{Kind::AngularVelocity, body}, {Kind::AngularAcceleration, body}});
        for (int g = 0; g < static_cast<int>(model.guides.size()); ++g)
            if (model.guides[static_cast<std::size_t>(g)].body == body)
                set.insert(set.end(), {{Kind::VelocityAlongLine, body, g}, {Kind::AccelerationAlongLine, body, g}});
    }
    return set;
}

namespace {

// A link's angular velocity or acceleration from its first two points P0, P1 (a constant distance, so that
// d = P1 - P0 turns without stretching): omega = (d x d') / |d|^2, alpha = (d x d'') / |d|^2.
double turning(const LinkageModel& model, const KinematicData& data, int j, int body, bool acceleration) {
    const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
    const int i = b.points[0], k = b.points[1];
    const Vector2d d = data.position_of(j, k) - data.position_of(j, i);
    const Vector2d rate = acceleration ? Vector2d(data.acceleration_of(j, k) - data.acceleration_of(j, i))
                                       : Vector2d(data.velocity_of(j, k) - data.velocity_of(j, i));
    return cross(d, rate) / d.squaredNorm();
}

// A block's velocity or acceleration along its line, relative to the line's carrier: the derivatives of
// s = u . (P - E0). On the ground u is constant; on a moving carrier u = E / |E|, E = E1 - E0 of constant
// length, so that s' = (E' . w + E . w') / |E| and s'' = (E'' . w + 2 E' . w' + E . w'') / |E|, w = P - E0.
double sliding(const LinkageModel& model, const KinematicData& data, int j, const GuideModel& guide, bool acceleration) {
    const int P = model.bodies[static_cast<std::size_t>(guide.body)].points[0];
    if (guide.carrier == 0)
        return guide.direction.dot(acceleration ? data.acceleration_of(j, P) : data.velocity_of(j, P));
    const int e0 = guide.line_points[0], e1 = guide.line_points[1];
    const Vector2d E = data.position_of(j, e1) - data.position_of(j, e0);
    const Vector2d dE = data.velocity_of(j, e1) - data.velocity_of(j, e0);
    const Vector2d w = data.position_of(j, P) - data.position_of(j, e0);
    const Vector2d dw = data.velocity_of(j, P) - data.velocity_of(j, e0);
    if (!acceleration) return (dE.dot(w) + E.dot(dw)) / E.norm();
    const Vector2d ddE = data.acceleration_of(j, e1) - data.acceleration_of(j, e0);
    const Vector2d ddw = data.acceleration_of(j, P) - data.acceleration_of(j, e0);
    return (ddE.dot(w) + 2.0 * dE.dot(dw) + E.dot(ddw)) / E.norm();
}

}  // namespace

double kinematic_group(const LinkageModel& model, const KinematicData& data, int j, const KinematicGroupModel& group) {
    using Kind = KinematicGroupModel::Kind;
    const double w = data.omega;
    const double x = data.characteristic_length[static_cast<std::size_t>(j)];
    switch (group.kind) {
        case Kind::AngularVelocity: return turning(model, data, j, group.body, false) / w;
        case Kind::AngularAcceleration: return turning(model, data, j, group.body, true) / (w * w);
        case Kind::VelocityAlongLine:
            return sliding(model, data, j, model.guides[static_cast<std::size_t>(group.guide)], false) / (x * w);
        case Kind::AccelerationAlongLine:
            return sliding(model, data, j, model.guides[static_cast<std::size_t>(group.guide)], true) / (x * w * w);
    }
    return 0.0;
}

GroundPivotMotion ground_pivot_motion(const LinkageModel& model, const KinematicData& data, int body) {
    const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
    auto axis = [&](int j) { return Vector2d(data.position_of(j, b.points[1]) - data.position_of(j, b.points[0])); };
    // The angle from the first state's direction, followed state by state (each step well under half a turn).
    double angle = 0.0, low = 0.0, high = 0.0;
    Vector2d previous = axis(0);
    for (int j = 1; j < data.size(); ++j) {
        const Vector2d d = axis(j);
        angle += std::atan2(cross(previous, d), previous.dot(d));
        low = std::min(low, angle), high = std::max(high, angle);
        previous = d;
    }
    // Over one turn it comes back to its pose: a net angle of a whole turn, or none.
    return {std::abs(angle) > std::numbers::pi, high - low};
}

DimensionlessState paper_kinematic_groups(const LinkageModel& model, const KinematicData& data, int j) {
    std::array<double, 3> pi{};
    for (std::size_t k = 0; k < 3; ++k)
        if (model.paper_groups[k] >= 0)
            pi[k] = kinematic_group(model, data, j, model.kinematic_groups[static_cast<std::size_t>(model.paper_groups[k])]);
    return {pi[0], pi[1], pi[2], 0.0, 0.0};
}

LinkInertia body_inertia(const BodyModel& body, const DesignVector& z) {
    const int b = body.design_block;
    return {body.mass, Vector2d(z(b + 1), z(b + 2)), z(b)};
}

std::array<PointMass, 3> body_point_masses(const LinkageModel& model, int body, const DesignVector& z) {
    return equimomental_triangle(body_inertia(model.bodies[static_cast<std::size_t>(body)], z), model.triangle_orientation);
}

Screw body_inertial_screw(const LinkageModel& model, const KinematicData& data, int j, int body, const DesignVector& z) {
    const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
    if (b.designed()) return inertial_screw(body_point_masses(model, body, z), body_motion(model, data, j, body));
    return point_mass_inertial_screw(b, data, j);
}

std::vector<Parameter> speed_parameters(const Mechanism& mechanism) {
    // The driven link by its name: a preset's crank, a planar file's driver.
    const std::string driver = mechanism.is_planar()
                                   ? mechanism.planar().links[static_cast<std::size_t>(mechanism.planar().driver)].name
                                   : "crank";
    return {{"speed_rpm", "n", driver + " speed", "rpm", {mechanism.speed_rpm}},
            {"omega_rad_per_s", "omega", driver + " angular speed", "rad/s", {mechanism.omega()}, true}};
}

std::vector<Parameter> total_mass_and_triangle_parameters(const Mechanism& mechanism) {
    return {{"total_mass_kg", "m", "total moving mass (Eq. 6-7)", "kg", {mechanism.total_mass()}, true},
            {"triangle_orientation_deg", "gamma", "orientation of the point-mass triangles", "deg",
             {mechanism.triangle_orientation * 180.0 / std::numbers::pi}}};
}

std::vector<DesignVariable> design_variables(const LinkageModel& model) {
    static constexpr std::array<const char*, 3> kRoles = {"radius of gyration about the normal axis",
                                                          "centre of mass x in the link frame",
                                                          "centre of mass y in the link frame"};
    static constexpr std::array<DesignVariable::Quantity, 3> kQuantities = {
        DesignVariable::Quantity::Radius, DesignVariable::Quantity::CentreX, DesignVariable::Quantity::CentreY};
    std::vector<DesignVariable> design;
    for (const BodyModel& body : model.bodies) {
        if (!body.designed()) continue;
        if (body.design_block != static_cast<int>(design.size()))
            throw std::logic_error("the designed bodies' blocks of z must follow one another in body order");
        for (int k = 0; k < 3; ++k)
            design.push_back({design_variable_name(static_cast<int>(design.size())), "m", body.name, kRoles[k], kQuantities[k]});
    }
    return design;
}

LinkageModel slider_crank_model(const Mechanism& mechanism);
LinkageModel four_bar_model(const Mechanism& mechanism);
PlanarLinkage slider_crank_as_planar(const SliderCrank& linkage);
PlanarLinkage four_bar_as_planar(const FourBar& linkage);

LinkageModel linkage_model(const Mechanism& mechanism) {
    if (mechanism.is_planar()) return planar_linkage_model(mechanism.planar(), mechanism);
    return mechanism.is_four_bar() ? four_bar_model(mechanism) : slider_crank_model(mechanism);
}

PlanarLinkage preset_as_planar(const Mechanism& mechanism) {
    if (mechanism.is_planar()) return mechanism.planar();
    return mechanism.is_four_bar() ? four_bar_as_planar(mechanism.four_bar()) : slider_crank_as_planar(mechanism.slider_crank());
}

}  // namespace equibal
