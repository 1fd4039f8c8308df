#include "model.hpp"

#include <numbers>
#include <stdexcept>

namespace equibal {

KinematicData kinematics(const LinkageModel& model, int states) { return model.kinematics(model, states); }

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
    return {{"speed_rpm", "n", "crank speed", "rpm", {mechanism.speed_rpm}},
            {"omega_rad_per_s", "omega", "crank angular speed", "rad/s", {mechanism.omega()}, true}};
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
