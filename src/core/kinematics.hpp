#pragma once
// Kinematics in natural coordinates (Eq. 3-4). A linkage is a set of constraints Phi(q) = 0 plus a driving
// coordinate turned at constant speed; the solver below knows nothing else about it, so each planar linkage
// is a constraint class (the slider-crank's and the four-bar's below), not new solver code. Their sweeps feed
// the linkage model's KinematicData (core/model.hpp); nothing after it sees q.
#include <cmath>
#include <limits>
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
    static constexpr int kDriver = 4;  // phi, the crank angle: the driver comes last
    using Coordinates = Eigen::Matrix<double, kCoordinates, 1>;
    using Residual = Eigen::Matrix<double, kConstraints, 1>;
    using Jacobian = Eigen::Matrix<double, kConstraints, kCoordinates>;

    explicit SliderCrankLinkage(const SliderCrank& linkage);

    // Phi (Eq. 3) and Phi_q at q; the second form gives Phi_q alone.
    void evaluate(const Coordinates& q, Residual& Phi, Jacobian& Phi_q) const;
    void evaluate(const Coordinates& q, Jacobian& Phi_q) const;
    // dPhi_q/dt * dq: the velocity-dependent term of Eq. 4.
    Residual jacobian_rate_times_velocity(const Coordinates& q, const Coordinates& dq) const;
    // A start for Newton-Raphson at crank angle phi: the slider ahead of B along u_AC.
    Coordinates initial_guess(double phi) const;
    // Which of the two assemblies q is in: +1 with the slider ahead of B along u_AC, -1 behind it.
    int assembly(const Coordinates& q) const { return u_.dot(C(q) - B(q)) >= 0.0 ? 1 : -1; }
    // A length that sets the scale of the convergence test [m].
    double length_scale() const { return l1_ + l2_; }

    static Vector2d B(const Coordinates& q) { return q.segment<2>(0); }
    static Vector2d C(const Coordinates& q) { return q.segment<2>(2); }

private:
    // (cos phi, sin phi). The solver asks for the same angle several times per state, and the trigonometry
    // would otherwise cost as much as the rest of the state; so the last one is kept (one linkage per sweep).
    const Vector2d& crank_direction(double phi) const;

    double l1_, l2_;
    Vector2d O_, A_, u_;
    mutable double cached_phi_ = std::numeric_limits<double>::quiet_NaN();
    mutable Vector2d cached_direction_;
};

// Eq. 3 for the four-bar, q = [xB, yB, xC, yC, phi]: |BC| = l2, |DC| = l3 and B on the crank circle.
class FourBarLinkage {
public:
    static constexpr int kCoordinates = 5;
    static constexpr int kConstraints = 4;
    static constexpr int kDriver = 4;
    using Coordinates = Eigen::Matrix<double, kCoordinates, 1>;
    using Residual = Eigen::Matrix<double, kConstraints, 1>;
    using Jacobian = Eigen::Matrix<double, kConstraints, kCoordinates>;

    explicit FourBarLinkage(const FourBar& linkage);

    void evaluate(const Coordinates& q, Residual& Phi, Jacobian& Phi_q) const;
    void evaluate(const Coordinates& q, Jacobian& Phi_q) const;
    Residual jacobian_rate_times_velocity(const Coordinates& q, const Coordinates& dq) const;
    // The closed-form position at crank angle phi in the linkage's assembly: C where the circles about B
    // (radius l2) and D (radius l3) meet, on the assembly's side of the line from B to D.
    Coordinates initial_guess(double phi) const;
    // +1 with C to the left of the directed line from B to D (open), -1 to its right (crossed).
    int assembly(const Coordinates& q) const { return cross(D_ - B(q), C(q) - B(q)) >= 0.0 ? 1 : -1; }
    double length_scale() const { return l1_ + l2_ + l3_; }

    static Vector2d B(const Coordinates& q) { return q.segment<2>(0); }
    static Vector2d C(const Coordinates& q) { return q.segment<2>(2); }

private:
    double l1_, l2_, l3_;
    Vector2d O_, D_;
    int side_;  // +1 open, -1 crossed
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
// for the dependent coordinates (the driver is prescribed); each state starts from a Taylor prediction off the
// previous one, so two iterations reach rounding (the first state and the one at half a turn start from the
// linkage's guess: two continuations run side by side). A prediction that crosses to the other assembly (a coarse
// step, or a step past a near-locked position) is caught by the linkage's assembly label, and that state is
// solved again from the linkage's own guess.
// Beyond this crank step [rad] a Taylor prediction is not even tried.
inline constexpr double kMaxPredictedStep = 10.0 * std::numbers::pi / 180.0;

template <class Linkage>
KinematicSweepOf<Linkage::kCoordinates> sweep(const Linkage& linkage, int states, double omega) {
    constexpr int N = Linkage::kCoordinates;
    constexpr int M = Linkage::kConstraints;
    constexpr int D = Linkage::kDriver;
    static_assert(M == N - 1 && D == N - 1, "one driving coordinate, the last one");
    using Vec = Eigen::Matrix<double, N, 1>;
    using Dependent = Eigen::Matrix<double, M, 1>;
    using Square = Eigen::Matrix<double, M, M>;
    // q = [dependent coordinates; driver], so Phi_q = [Phi_d  Phi_phi].
    auto with_driver = [](const Dependent& d, double driver) {
        Vec v;
        v << d, driver;
        return v;
    };

    if (states < 2) throw std::invalid_argument("sweep: at least 2 states are needed to cover a turn");
    if (!(omega > 0.0) || !std::isfinite(omega)) throw std::invalid_argument("sweep: the crank speed must be positive");
    KinematicSweepOf<N> out{omega, std::vector<double>(states), std::vector<Vec>(states), std::vector<Vec>(states),
                            std::vector<Vec>(states)};
    const double step = 2.0 * std::numbers::pi / (states - 1);
    const double dt = step / omega;
    // Newton's error after a step of size |delta| is about |delta|^2 / l: stop once that is below rounding.
    const double scale = linkage.length_scale();
    const double converged_step = std::sqrt(1e-16) * scale;

    // Newton-Raphson from q at the driver's value in q; true when converged, with Phi_q and the inverse of
    // Phi_d at the solution.
    auto newton = [&](Vec& q, typename Linkage::Jacobian& J, Square& inverse) {
        double last_step = 0.0;
        for (int iteration = 0; iteration < 50; ++iteration) {
            typename Linkage::Residual residual;
            linkage.evaluate(q, residual, J);
            inverse = J.template leftCols<M>().inverse();
            const Dependent delta = -inverse * residual;
            q.template head<M>() += delta;
            last_step = delta.template lpNorm<Eigen::Infinity>();
            if (last_step < converged_step) break;
        }
        if (!(last_step < converged_step) || !q.allFinite() || !inverse.allFinite()) return false;
        // Phi_q at q - delta equals Phi_q at q to 1e-11 relative; only a larger last step needs a new one.
        if (last_step > 1e-11 * scale) {
            linkage.evaluate(q, J);
            inverse = J.template leftCols<M>().inverse();
        }
        return true;
    };

    const int assembly = linkage.assembly(linkage.initial_guess(0.0));
    // State j, predicted from state j - 1 when `continued`.
    auto solve_state = [&](int j, bool continued) {
        const double phi = step * j;
        const bool predict = continued && step <= kMaxPredictedStep;
        Vec q = predict ? Vec(out.q[j - 1] + out.dq[j - 1] * dt + 0.5 * out.ddq[j - 1] * dt * dt)
                        : linkage.initial_guess(phi);
        q(D) = phi;
        typename Linkage::Jacobian J;
        Square inverse;
        bool solved = newton(q, J, inverse) && linkage.assembly(q) == assembly;
        if (!solved) {
            q = linkage.initial_guess(phi);
            solved = newton(q, J, inverse) && linkage.assembly(q) == assembly;
        }
        if (!solved)
            throw std::runtime_error("the position analysis did not converge at crank angle " +
                                     std::to_string(phi * 180.0 / std::numbers::pi) + " deg");
        // Velocities: Phi_q dq = 0 with the driver at speed omega; accelerations from Eq. 4, dd(phi) = 0.
        out.crank_angle[j] = phi;
        out.q[j] = q;
        out.dq[j] = with_driver(-inverse * (J.col(D) * omega), omega);
        out.ddq[j] = with_driver(-inverse * linkage.jacobian_rate_times_velocity(q, out.dq[j]), 0.0);
    };

    // Each state waits for the one before it (a chain of small dependent solves), so two continuations, one
    // from 0 and one from half a turn, run side by side: they are independent, and the processor overlaps them.
    const int half = states / 2;
    for (int i = 0; i < half; ++i) {
        solve_state(i, i > 0);
        solve_state(half + i, i > 0);
    }
    if (states % 2 == 1) solve_state(states - 1, true);
    return out;
}

// The sweep of each linkage, compiled beside its constraints so that they inline into the Newton loop.
KinematicSweep sweep(const SliderCrank& linkage, int states, double omega);
KinematicSweep sweep(const FourBar& linkage, int states, double omega);
// The sweep of a mechanism's linkage (either kind: both have q = [xB, yB, xC, yC, phi]).
KinematicSweep sweep(const Mechanism& mechanism, int states);

}  // namespace equibal
