#include "objective.hpp"

#include <stdexcept>

namespace equibal {

namespace {

DimensionlessState coefficients_at(const KinematicSweep& k, int j, const Vector2d& O, const Vector2d& u,
                                   const Scales& scales, const Screw& shaking) {
    using L = SliderCrankLinkage;
    const double x = (L::C(k.q[j]) - O).norm(), w = k.omega;
    const Vector2d d = L::C(k.q[j]) - L::B(k.q[j]);
    const Vector2d dd = L::C(k.ddq[j]) - L::B(k.ddq[j]);
    // |d| is constant, so the coupler's angular acceleration is (d x dd) / |d|^2.
    const double alpha = cross(d, dd) / d.squaredNorm();
    return {u.dot(L::C(k.dq[j])) / (x * w), u.dot(L::C(k.ddq[j])) / (x * w * w), alpha / (w * w),
            force_coefficient(shaking, x, scales), torque_coefficient(shaking, x, scales)};
}

}  // namespace

DimensionlessState dimensionless(const Mechanism& m, const KinematicSweep& k, int j, const Screw& shaking) {
    return coefficients_at(k, j, m.crank_pivot, m.slide_unit(), Scales::of(m), shaking);
}

std::vector<DimensionlessState> kinematic_coefficients(const Mechanism& m, const KinematicSweep& k) {
    const Vector2d u = m.slide_unit();
    const Scales scales = Scales::of(m);
    std::vector<DimensionlessState> out;
    out.reserve(k.size());
    for (int j = 0; j < k.size(); ++j) out.push_back(coefficients_at(k, j, m.crank_pivot, u, scales, Screw::Zero()));
    return out;
}

double objective_from_coefficients(std::span<const DimensionlessState> states, double nu) {
    double f = 0.0;
    for (const DimensionlessState& d : states) f += force_weight(nu) * d.Pi4 * d.Pi4 + torque_weight(nu) * d.Pi5 * d.Pi5;
    return f;
}

Eigen::Vector3d state_weights(double nu, const Scales& s, double x) {
    const double F = force_scale(x, s), T = torque_scale(x, s);
    const double wF = force_weight(nu) / (F * F);
    return {torque_weight(nu) / (T * T), wF, wF};
}

double objective_from_shaking(std::span<const Screw> shaking, std::span<const double> x, double nu, const Scales& s) {
    if (shaking.size() != x.size())
        throw std::invalid_argument("objective_from_shaking: one characteristic length per shaking screw expected");
    double f = 0.0;
    for (std::size_t j = 0; j < shaking.size(); ++j)
        f += shaking[j].cwiseAbs2().dot(state_weights(nu, s, x[j]));
    return f;
}

ObjectiveForm collapse_objective(const ShakingModel& model, double nu, const Scales& s) {
    ObjectiveForm form{Eigen::Matrix<double, 6, 6>::Zero(), Eigen::Matrix<double, 6, 1>::Zero(), 0.0};
    for (int j = 0; j < model.size(); ++j) {
        const StateRegressor& r = model.states[j];
        const Eigen::Vector3d w = state_weights(nu, s, model.slider_distance[j]);
        const Eigen::Matrix<double, 3, 6> WY = w.asDiagonal() * r.shaking;
        for (int col = 0; col < 6; ++col)  // H is symmetric: its lower triangle, mirrored below
            form.H.col(col).tail(6 - col).noalias() += r.shaking.rightCols(6 - col).transpose() * WY.col(col);
        form.g.noalias() += WY.transpose() * r.shaking0;
        form.c += r.shaking0.dot(w.asDiagonal() * r.shaking0);
    }
    form.H.triangularView<Eigen::StrictlyUpper>() = form.H.transpose();
    return form;
}

double objective(const ObjectiveForm& form, const Mechanism& m, const DesignVector& z, DesignVector* gradient) {
    InertialParameters dfdpi;
    const double f = form(inertial_parameters(m, z), gradient ? &dfdpi : nullptr);
    if (gradient) *gradient = inertial_parameters_jacobian(m, z).transpose() * dfdpi;
    return f;
}

}  // namespace equibal
