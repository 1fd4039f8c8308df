#include "objective.hpp"

#include <stdexcept>

namespace equibal {

DimensionlessState dimensionless(const LinkageModel& model, const KinematicData& data, int j, const Screw& shaking) {
    const double x = data.characteristic_length[j];
    const Scales scales = Scales::of(model);
    DimensionlessState d = data.kinematic_groups[j];
    d.Pi4 = force_coefficient(shaking, x, scales);
    d.Pi5 = torque_coefficient(shaking, x, scales);
    return d;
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

namespace {

// The sums of collapse_objective with N design variables known when compiling (N = Eigen::Dynamic: any).
// Each state's Y is 3 x n, stored column after column, so a fixed-size view of it is its own data.
template <int N>
ObjectiveForm collapse(const ShakingModel& model, int n, double nu, const Scales& s) {
    using Square = Eigen::Matrix<double, N, N, 0, (N > 0 ? N : kMaxDesignSize), (N > 0 ? N : kMaxDesignSize)>;
    using Column = Eigen::Matrix<double, N, 1, 0, (N > 0 ? N : kMaxDesignSize), 1>;
    using Regressor = Eigen::Matrix<double, 3, N, 0, 3, (N > 0 ? N : kMaxDesignSize)>;
    Square H = Square::Zero(n, n);
    Column g = Column::Zero(n);
    double c = 0.0;
    for (int j = 0; j < model.size(); ++j) {
        const StateRegressor& r = model.states[j];
        const Eigen::Map<const Regressor> Y(r.shaking.data(), 3, n);
        const Eigen::Vector3d w = state_weights(nu, s, model.characteristic_length[j]);
        const Regressor WY = w.asDiagonal() * Y;
        for (int col = 0; col < n; ++col)  // H is symmetric: its lower triangle, mirrored below
            H.col(col).tail(n - col).noalias() += Y.rightCols(n - col).transpose() * WY.col(col);
        g.noalias() += WY.transpose() * r.shaking0;
        c += r.shaking0.dot(w.asDiagonal() * r.shaking0);
    }
    H.template triangularView<Eigen::StrictlyUpper>() = H.transpose();
    return {H, g, c};
}

}  // namespace

ObjectiveForm collapse_objective(const ShakingModel& model, double nu, const Scales& s) {
    const int n = model.size() > 0 ? static_cast<int>(model.states[0].shaking.cols()) : 0;
    // The slider-crank's 6 and the four-bar's 9 variables at compiled sizes: several times faster per state.
    if (n == 6) return collapse<6>(model, n, nu, s);
    if (n == 9) return collapse<9>(model, n, nu, s);
    return collapse<Eigen::Dynamic>(model, n, nu, s);
}

double objective(const ObjectiveForm& form, const LinkageModel& m, const DesignVector& z, DesignVector* gradient) {
    InertialParameters dfdpi;
    const double f = form(inertial_parameters(m, z), gradient ? &dfdpi : nullptr);
    if (gradient) *gradient = inertial_parameters_jacobian(m, z).transpose().lazyProduct(dfdpi);
    return f;
}

}  // namespace equibal
