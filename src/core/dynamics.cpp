#include "dynamics.hpp"

#include <stdexcept>

namespace equibal {

NetworkPose network_pose(const LinkageModel& model, const KinematicData& data, int j) {
    const std::span<const Vector2d> directions =
        data.slide_count > 0 ? data.directions(j) : std::span<const Vector2d>(model.directions);
    return {std::span<const Vector2d>(data.positions(j), data.point_count), directions};
}

Loads loads_direct(const LinkageModel& model, const KinematicData& data, int j, const DesignVector& z) {
    const CouplingNetwork& network = model.network;
    // D'Alembert: the inertial screws are known actions on each moving body, in cut order.
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNetworkRows, 1> external(3 * network.cuts());
    for (int body = 1; body <= network.cuts(); ++body)
        external.segment<3>(3 * (body - 1)) = body_inertial_screw(model, data, j, body, z);
    const NetworkPose pose = network_pose(model, data, j);
    const JointActions psi = solve_network(network, pose, external);
    return {network.ground_load_map(pose) * psi, psi(model.motor_unknown), psi};
}

InertialParameters inertial_parameters(const LinkageModel& model, const DesignVector& z) {
    InertialParameters pi(z.size());
    for (const BodyModel& body : model.bodies)
        if (body.designed()) pi.segment<3>(body.design_block) = equibal::inertial_parameters(body_inertia(body, z));
    return pi;
}

DesignMatrix inertial_parameters_jacobian(const LinkageModel& model, const DesignVector& z, RadiusVariable radius) {
    DesignMatrix J = DesignMatrix::Zero(z.size(), z.size());
    for (const BodyModel& body : model.bodies) {
        if (!body.designed()) continue;
        const int b = body.design_block;
        const double mass = body.mass, r = z(b), x = z(b + 1), y = z(b + 2);
        // rows (m x, m y, m (r^2 + x^2 + y^2)), columns (r or s = r^2, x, y)
        const double dpi3 = radius == RadiusVariable::Squared ? mass : 2 * mass * r;
        J.block<3, 3>(b, b) << 0.0, mass, 0.0,
                               0.0, 0.0, mass,
                               dpi3, 2 * mass * x, 2 * mass * y;
    }
    return J;
}

Screw ShakingModel::shaking(int j, const InertialParameters& pi) const {
    return states[j].shaking.lazyProduct(pi) + states[j].shaking0;
}

ShakingModel shaking_model(const LinkageModel& model, const KinematicData& data) {
    const int cuts = model.network.cuts();
    ShakingModel out;
    out.crank_angle = data.crank_angle;
    out.characteristic_length = data.characteristic_length;
    out.cuts = cuts;
    out.motor_unknown = model.motor_unknown;
    out.network = model.network;
    out.fixed_directions = model.directions;
    // The fast solve eliminates the force rows once: right only while no slide direction moves.
    if (cuts == kRegressorCuts && model.slides_on_ground) out.fast.emplace(model.network, model.directions);
    for (int cut = 0; cut < cuts; ++cut) out.design_block.push_back(model.bodies[static_cast<std::size_t>(cut + 1)].design_block);
    const int n = model.design_size();
    out.states.resize(static_cast<std::size_t>(data.size()));
    out.known0.resize(static_cast<std::size_t>(data.size()) * cuts);
    for (int j = 0; j < data.size(); ++j) {
        StateRegressor& r = out.states[static_cast<std::size_t>(j)];
        r.shaking.setZero(3, n);
        r.shaking0.setZero();
        for (int body = 1; body <= cuts; ++body) {
            const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
            Screw& e = out.known0[static_cast<std::size_t>(j) * cuts + body - 1];
            if (b.designed()) {
                // Eq. 2 as W [m; pi]: the first column goes with the fixed mass, the rest with pi.
                const Eigen::Matrix<double, 3, 4> W = inertial_screw_regressor(body_motion(model, data, j, body));
                r.shaking.middleCols<3>(b.design_block) = W.rightCols<3>();
                e = b.mass * W.col(0);
            } else {
                e = point_mass_inertial_screw(b, data, j);
            }
            r.shaking0 += e;
        }
    }
    return out;
}

}  // namespace equibal
