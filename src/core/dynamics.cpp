#include "dynamics.hpp"

namespace equibal {

const CouplingNetwork& slider_crank_network() {
    static const CouplingNetwork network(4, {
        {"O", CouplingKind::Revolute, kGround, kCrank, kPointO},
        {"B", CouplingKind::Revolute, kCrank, kCoupler, kPointB},
        {"C", CouplingKind::Revolute, kCoupler, kSlider, kPointC},
        {"P", CouplingKind::Prismatic, kGround, kSlider, kPointC, 0},
        {"M", CouplingKind::Couple, kGround, kCrank},
    });
    return network;
}

int motor_unknown() {
    static const int index = slider_crank_network().first_unknown(slider_crank_network().coupling_index("M"));
    return index;
}

namespace {

// state_at with the slide's unit direction already normalised (it is the same at every state).
SliderCrankState state_at(const Mechanism& mechanism, const Vector2d& slide_unit, const KinematicSweep& kinematics,
                          int j) {
    using L = SliderCrankLinkage;
    const auto& q = kinematics.q[j];
    const auto& ddq = kinematics.ddq[j];
    const Vector2d O = mechanism.crank_pivot, B = L::B(q), C = L::C(q);
    const Vector2d ddB = L::B(ddq), ddC = L::C(ddq);
    SliderCrankState s;
    s.points = {O, B, C};
    s.directions = {slide_unit};
    s.crank = {O, B - O, Vector2d::Zero(), ddB, mechanism.crank_length};
    s.coupler = {B, C - B, ddB, ddC - ddB, mechanism.coupler_length};
    s.slider_acceleration = ddC;
    return s;
}

Screw slider_inertial_screw(double mass, const SliderCrankState& s) {
    return -mass * force_screw(s.points[kPointC], s.slider_acceleration);
}

}  // namespace

LinkInertia link_inertia(const DesignedLink& link, const DesignVector& z) {
    return {link.mass, Vector2d(z(link.block + 1), z(link.block + 2)), z(link.block)};
}

SliderCrankState state_at(const Mechanism& mechanism, const KinematicSweep& kinematics, int j) {
    return state_at(mechanism, mechanism.slide_unit(), kinematics, j);
}

Loads loads_direct(const Mechanism& m, const SliderCrankState& s, const DesignVector& z) {
    const auto& network = slider_crank_network();
    // D'Alembert: the inertial screws are known actions on each moving body, in cut order.
    Eigen::Matrix<double, 9, 1> external;
    const auto links = designed_links(m);
    external << inertial_screw(equimomental_triangle(link_inertia(links[0], z), m.triangle_orientation), s.crank),
        inertial_screw(equimomental_triangle(link_inertia(links[1], z), m.triangle_orientation), s.coupler),
        slider_inertial_screw(m.slider_mass, s);
    const JointActions psi = solve_network(network, s.pose(), external);
    return {network.ground_load_map(s.pose()) * psi, psi(motor_unknown()), psi};
}

InertialParameters inertial_parameters(const Mechanism& m, const DesignVector& z) {
    InertialParameters pi;
    for (const DesignedLink& link : designed_links(m))
        pi.segment<3>(link.block) = equibal::inertial_parameters(link_inertia(link, z));
    return pi;
}

Eigen::Matrix<double, 6, 6> inertial_parameters_jacobian(const Mechanism& m, const DesignVector& z, RadiusVariable radius) {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    for (const DesignedLink& link : designed_links(m)) {
        const int b = link.block;
        const double mass = link.mass, r = z(b), x = z(b + 1), y = z(b + 2);
        // rows (m x, m y, m (r^2 + x^2 + y^2)), columns (r or s = r^2, x, y)
        const double dpi3 = radius == RadiusVariable::Squared ? mass : 2 * mass * r;
        J.block<3, 3>(b, b) << 0.0, mass, 0.0,
                               0.0, 0.0, mass,
                               dpi3, 2 * mass * x, 2 * mass * y;
    }
    return J;
}

Screw ShakingModel::shaking(int j, const InertialParameters& pi) const {
    return states[j].shaking * pi + states[j].shaking0;
}

ShakingModel shaking_model(const Mechanism& m, const KinematicSweep& kinematics) {
    const std::array<Vector2d, 1> directions = {m.slide_unit()};
    ShakingModel model{{}, {}, {}, FixedDirectionSolver<3>(slider_crank_network(), directions)};
    model.states.reserve(kinematics.size());
    model.crank_angle.reserve(kinematics.size());
    model.slider_distance.reserve(kinematics.size());
    for (int j = 0; j < kinematics.size(); ++j) {
        const SliderCrankState s = state_at(m, directions[0], kinematics, j);
        // Eq. 2 as W [m; pi]: the first column goes with the fixed mass, the rest with pi.
        const Eigen::Matrix<double, 3, 4> W1 = inertial_screw_regressor(s.crank);
        const Eigen::Matrix<double, 3, 4> W2 = inertial_screw_regressor(s.coupler);
        StateRegressor r;
        r.shaking << W1.rightCols<3>(), W2.rightCols<3>();
        r.known0 = {m.crank_mass * W1.col(0), m.coupler_mass * W2.col(0), slider_inertial_screw(m.slider_mass, s)};
        r.shaking0 = r.known0[0] + r.known0[1] + r.known0[2];
        r.points = s.points;
        model.states.push_back(r);
        model.crank_angle.push_back(kinematics.crank_angle[j]);
        model.slider_distance.push_back((s.points[kPointC] - s.points[kPointO]).norm());
    }
    return model;
}

}  // namespace equibal
