#pragma once
// Dimensionless coefficients (Sec. 3.1, Eq. 6-7) and the objective of Eq. 8.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "dynamics.hpp"
#include "model.hpp"
#include "values.hpp"

namespace equibal {

// The repeating variables of the Buckingham-pi analysis: m (total moving mass), omega; x is per state.
struct Scales {
    double mass;   // m, every moving body's mass [kg]
    double omega;  // [rad/s]
    static Scales of(const LinkageModel& m) { return {m.total_mass, m.omega}; }
};

// Pi1..Pi5 at state j for that state's shaking screw: the kinematic groups of the data, Eq. 6 and Eq. 7.
DimensionlessState dimensionless(const LinkageModel& model, const KinematicData& data, int j, const Screw& shaking);
// The scales of Eq. 6 and Eq. 7 at a state where the characteristic length is x [m]: m x omega^2 [N] and
// m x^2 omega^2 [N m].
inline double force_scale(double x, const Scales& s) { return s.mass * x * s.omega * s.omega; }
inline double torque_scale(double x, const Scales& s) { return s.mass * x * x * s.omega * s.omega; }
// Eq. 6 and Eq. 7 for one state's shaking screw, x the characteristic length at that state.
inline double force_coefficient(const Screw& shaking, double x, const Scales& s) {
    return shaking.tail<2>().norm() / force_scale(x, s);
}
inline double torque_coefficient(const Screw& shaking, double x, const Scales& s) {
    return shaking(0) / torque_scale(x, s);
}

// Eq. 8, the one definition: the weights of the two coefficients, and the sum over the states.
inline double force_weight(double nu) { return 1.0 - nu; }
inline double torque_weight(double nu) { return nu; }
double objective_from_coefficients(std::span<const DimensionlessState> states, double nu);

// The same weights on the shaking screw at one state: f_j = s^T diag(w_tau, w_F, w_F) s.
Eigen::Vector3d state_weights(double nu, const Scales& scales, double characteristic_length);

// Eq. 8 summed state by state from the shaking screws.
double objective_from_shaking(std::span<const Screw> shaking, std::span<const double> characteristic_length, double nu,
                              const Scales& scales);

// With shaking_j = Y_j pi + y0_j, Eq. 8 collapses to f = pi^T H pi + 2 g^T pi + c, built once.
struct ObjectiveForm {
    DesignMatrix H;
    InertialParameters g;
    double c;
    // f at pi, and df/dpi = 2 (H pi + g) where asked: the one evaluation of the form.
    double operator()(const InertialParameters& pi, InertialParameters* gradient = nullptr) const {
        // lazyProduct: a coefficient-wise product, without the dispatch of Eigen's general matrix-vector
        // kernel, which costs more than the product itself at these sizes (at most kMaxDesignSize).
        const InertialParameters Hpi = H.lazyProduct(pi);
        if (gradient) *gradient = 2.0 * (Hpi + g);
        return pi.dot(Hpi) + 2.0 * g.dot(pi) + c;
    }
};
ObjectiveForm collapse_objective(const ShakingModel& model, double nu, const Scales& scales);

// f(z) and, where asked, its exact gradient df/dz.
double objective(const ObjectiveForm& form, const LinkageModel& model, const DesignVector& z,
                 DesignVector* gradient = nullptr);

}  // namespace equibal
