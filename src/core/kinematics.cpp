#include "kinematics.hpp"

namespace equibal {

SliderCrankLinkage::SliderCrankLinkage(const Mechanism& m)
    : l1_(m.crank_length), l2_(m.coupler_length), O_(m.crank_pivot), A_(m.slider_line_point), u_(m.slide_unit()) {}

SliderCrankLinkage::Residual SliderCrankLinkage::constraints(const Coordinates& q) const {
    const Vector2d d = C(q) - B(q);
    const Vector2d c = C(q) - A_;
    const double phi = q(4);
    return {d.squaredNorm() - l2_ * l2_,                   // |BC| = l2
            c.x() * u_.y() - c.y() * u_.x(),               // C on the slide line through A along u
            q(0) - O_.x() - l1_ * std::cos(phi),           // B on the crank circle
            q(1) - O_.y() - l1_ * std::sin(phi)};
}

SliderCrankLinkage::Jacobian SliderCrankLinkage::jacobian(const Coordinates& q) const {
    const Vector2d d = C(q) - B(q);
    const double phi = q(4);
    Jacobian J;
    J << -2 * d.x(), -2 * d.y(), 2 * d.x(), 2 * d.y(), 0.0,
         0.0, 0.0, u_.y(), -u_.x(), 0.0,
         1.0, 0.0, 0.0, 0.0, l1_ * std::sin(phi),
         0.0, 1.0, 0.0, 0.0, -l1_ * std::cos(phi);
    return J;
}

SliderCrankLinkage::Residual SliderCrankLinkage::jacobian_rate_times_velocity(const Coordinates& q,
                                                                              const Coordinates& dq) const {
    const Vector2d dd = C(dq) - B(dq);
    const double phi = q(4), dphi = dq(4);
    return {2.0 * dd.squaredNorm(), 0.0, l1_ * std::cos(phi) * dphi * dphi, l1_ * std::sin(phi) * dphi * dphi};
}

SliderCrankLinkage::Coordinates SliderCrankLinkage::initial_guess(double phi) const {
    const Vector2d B = O_ + l1_ * Vector2d(std::cos(phi), std::sin(phi));
    const Vector2d foot = A_ + u_ * u_.dot(B - A_);  // B projected on the slide line
    const double h2 = (B - foot).squaredNorm();
    const Vector2d C = foot + u_ * std::sqrt(std::max(l2_ * l2_ - h2, 0.0));
    Coordinates q;
    q << B, C, phi;
    return q;
}

KinematicSweep sweep(const Mechanism& mechanism, int states) {
    return sweep(SliderCrankLinkage(mechanism), states, mechanism.omega());
}

}  // namespace equibal
