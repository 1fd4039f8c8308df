#pragma once
// Kinematics in natural coordinates (Eq. 3-4). A linkage is a set of constraints Phi(q) = 0 plus a driving
// coordinate turned at constant speed; the solver below knows nothing else about it, so another planar
// linkage (a four-bar) is a new constraint class, not new solver code.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mechanism.hpp"

namespace equibal {

// Eq. 3 for the slider-crank, q = [xB, yB, xC, yC, phi].
class SliderCrankLinkage {
public:
    static constexpr int kCoordinates = 5;
    static constexpr int kConstraints = 4;
    static constexpr int kDriver = 4;  // phi, the crank angle
    using Coordinates = Eigen::Matrix<double, kCoordinates, 1>;
    using Residual = Eigen::Matrix<double, kConstraints, 1>;
    using Jacobian = Eigen::Matrix<double, kConstraints, kCoordinates>;

    explicit SliderCrankLinkage(const Mechanism& mechanism);

    Residual constraints(const Coordinates& q) const;  // Phi (Eq. 3)
    Jacobian jacobian(const Coordinates& q) const;     // Phi_q
    // dPhi_q/dt * dq: the velocity-dependent term of Eq. 4.
    Residual jacobian_rate_times_velocity(const Coordinates& q, const Coordinates& dq) const;
    // A start for Newton-Raphson at crank angle phi: the slider ahead of B along u_AC.
    Coordinates initial_guess(double phi) const;
    // A length that sets the scale of the convergence test [m].
    double length_scale() const { return l1_ + l2_; }

    static Vector2d B(const Coordinates& q) { return q.segment<2>(0); }
    static Vector2d C(const Coordinates& q) { return q.segment<2>(2); }

private:
    double l1_, l2_;
    Vector2d O_, A_, u_;
};

// q, dq, ddq at every state of one crank turn at constant speed.
template <int N>
struct KinematicSweepOf {
    using Coordinates = Eigen::Matrix<double, N, 1>;
    double omega;                     // crank speed [rad/s]
    std::vector<double> crank_angle;  // [rad]
    std::vector<Coordinates> q, dq, ddq;
    int size() const { return static_cast<int>(q.size()); }
};
using KinematicSweep = KinematicSweepOf<SliderCrankLinkage::kCoordinates>;

// States are `states` crank angles equally spaced from 0 to 2 pi inclusive. Newton-Raphson on the constraints
// plus the driving equation; each state starts from a Taylor prediction off the previous one.
template <class Linkage>
KinematicSweepOf<Linkage::kCoordinates> sweep(const Linkage& linkage, int states, double omega) {
    constexpr int N = Linkage::kCoordinates;
    constexpr int M = Linkage::kConstraints;
    static_assert(M == N - 1, "one driving coordinate");
    using Vec = Eigen::Matrix<double, N, 1>;
    using Mat = Eigen::Matrix<double, N, N>;

    KinematicSweepOf<N> out{omega, {}, {}, {}, {}};
    out.crank_angle.reserve(states);
    out.q.reserve(states);
    out.dq.reserve(states);
    out.ddq.reserve(states);

    const double step = 2.0 * std::numbers::pi / (states - 1);
    const double tolerance = 1e-14 * linkage.length_scale();
    Vec q = linkage.initial_guess(0.0);
    Mat J = Mat::Zero();
    J(N - 1, Linkage::kDriver) = 1.0;  // the driving equation q[driver] - phi = 0
    Eigen::PartialPivLU<Mat> lu;

    for (int j = 0; j < states; ++j) {
        const double phi = step * j;
        if (j > 0) {  // Taylor prediction over the time of one step
            const double dt = step / omega;
            q += out.dq.back() * dt + 0.5 * out.ddq.back() * dt * dt;
        }
        q(Linkage::kDriver) = phi;
        bool converged = false;
        for (int iteration = 0; iteration < 50 && !converged; ++iteration) {
            Vec residual;
            residual.template head<M>() = linkage.constraints(q);
            residual(N - 1) = 0.0;
            J.template topRows<M>() = linkage.jacobian(q);
            lu.compute(J);
            const Vec delta = lu.solve(-residual);
            q += delta;
            converged = delta.template lpNorm<Eigen::Infinity>() < tolerance;
        }
        if (!converged || !q.allFinite())
            throw std::runtime_error("the position analysis did not converge at crank angle " +
                                     std::to_string(phi * 180.0 / std::numbers::pi) + " deg");
        // The last factorisation is of Phi_q at q - delta, |delta| < 1e-14 l: the same to rounding.
        // Velocities: Phi_q dq = 0 with the driver at speed omega; accelerations from Eq. 4.
        Vec rhs = Vec::Zero();
        rhs(N - 1) = omega;
        const Vec dq = lu.solve(rhs);
        rhs.template head<M>() = -linkage.jacobian_rate_times_velocity(q, dq);
        rhs(N - 1) = 0.0;  // constant crank speed
        const Vec ddq = lu.solve(rhs);

        out.crank_angle.push_back(phi);
        out.q.push_back(q);
        out.dq.push_back(dq);
        out.ddq.push_back(ddq);
    }
    return out;
}

KinematicSweep sweep(const Mechanism& mechanism, int states);

}  // namespace equibal
