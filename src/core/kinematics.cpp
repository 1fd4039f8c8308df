#include "kinematics.hpp"

namespace equibal {

SliderCrankLinkage::SliderCrankLinkage(const SliderCrank& m)
    : l1_(m.crank_length), l2_(m.coupler_length), O_(m.crank_pivot), A_(m.slider_line_point), u_(m.slide_unit()) {}

void SliderCrankLinkage::evaluate(const Coordinates& q, Residual& Phi, Jacobian& Phi_q) const {
    evaluate(q, Phi_q);
    const Vector2d d = C(q) - B(q);
    const Vector2d c = C(q) - A_;
    // Phi_q's last column holds l1 (sin phi, -cos phi) in rows 3 and 4.
    const double l1_cos = -Phi_q(3, 4), l1_sin = Phi_q(2, 4);
    Phi << d.squaredNorm() - l2_ * l2_,        // |BC| = l2
           c.x() * u_.y() - c.y() * u_.x(),    // C on the slide line through A along u
           q(0) - O_.x() - l1_cos,             // B on the crank circle
           q(1) - O_.y() - l1_sin;
}

void SliderCrankLinkage::evaluate(const Coordinates& q, Jacobian& J) const {
    const Vector2d d = C(q) - B(q);
    const double phi = q(4);
    J << -2 * d.x(), -2 * d.y(), 2 * d.x(), 2 * d.y(), 0.0,
         0.0, 0.0, u_.y(), -u_.x(), 0.0,
         1.0, 0.0, 0.0, 0.0, l1_ * crank_direction(phi).y(),
         0.0, 1.0, 0.0, 0.0, -l1_ * crank_direction(phi).x();
}

SliderCrankLinkage::Residual SliderCrankLinkage::jacobian_rate_times_velocity(const Coordinates& q,
                                                                              const Coordinates& dq) const {
    const Vector2d dd = C(dq) - B(dq);
    const double phi = q(4), dphi = dq(4);
    const Vector2d e = crank_direction(phi);
    return {2.0 * dd.squaredNorm(), 0.0, l1_ * e.x() * dphi * dphi, l1_ * e.y() * dphi * dphi};
}

const Vector2d& SliderCrankLinkage::crank_direction(double phi) const {
    if (phi != cached_phi_) {
        cached_phi_ = phi;
        ::sincos(phi, &cached_direction_.y(), &cached_direction_.x());  // glibc: both at the cost of one
    }
    return cached_direction_;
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

FourBarLinkage::FourBarLinkage(const FourBar& f)
    : l1_(f.crank_length), l2_(f.coupler_length), l3_(f.rocker_length), O_(f.crank_pivot), D_(f.rocker_pivot),
      side_(f.assembly == Assembly::Open ? 1 : -1) {}

void FourBarLinkage::evaluate(const Coordinates& q, Residual& Phi, Jacobian& Phi_q) const {
    evaluate(q, Phi_q);
    const Vector2d d = C(q) - B(q), e = C(q) - D_;
    // As for the slider-crank, Phi_q's last column holds l1 (sin phi, -cos phi) in rows 3 and 4.
    const double l1_cos = -Phi_q(3, 4), l1_sin = Phi_q(2, 4);
    Phi << d.squaredNorm() - l2_ * l2_,  // |BC| = l2
           e.squaredNorm() - l3_ * l3_,  // |DC| = l3
           q(0) - O_.x() - l1_cos,       // B on the crank circle
           q(1) - O_.y() - l1_sin;
}

void FourBarLinkage::evaluate(const Coordinates& q, Jacobian& J) const {
    const Vector2d d = C(q) - B(q), e = C(q) - D_;
    double sin_phi, cos_phi;
    ::sincos(q(4), &sin_phi, &cos_phi);
    J << -2 * d.x(), -2 * d.y(), 2 * d.x(), 2 * d.y(), 0.0,
         0.0, 0.0, 2 * e.x(), 2 * e.y(), 0.0,
         1.0, 0.0, 0.0, 0.0, l1_ * sin_phi,
         0.0, 1.0, 0.0, 0.0, -l1_ * cos_phi;
}

FourBarLinkage::Residual FourBarLinkage::jacobian_rate_times_velocity(const Coordinates& q, const Coordinates& dq) const {
    const Vector2d dd = C(dq) - B(dq);
    const double dphi = dq(4);
    double sin_phi, cos_phi;
    ::sincos(q(4), &sin_phi, &cos_phi);
    return {2.0 * dd.squaredNorm(), 2.0 * C(dq).squaredNorm(), l1_ * cos_phi * dphi * dphi, l1_ * sin_phi * dphi * dphi};
}

FourBarLinkage::Coordinates FourBarLinkage::initial_guess(double phi) const {
    const Vector2d B = O_ + l1_ * Vector2d(std::cos(phi), std::sin(phi));
    const Vector2d b = D_ - B;
    const double distance = b.norm();
    const Vector2d along = b / distance;
    // C = B + a along + h S along: a from the two circles' equations, h on the assembly's side.
    const double a = (l2_ * l2_ - l3_ * l3_ + distance * distance) / (2.0 * distance);
    const double h = std::sqrt(std::max(l2_ * l2_ - a * a, 0.0));
    const Vector2d C = B + a * along + side_ * h * rotate90(along);
    Coordinates q;
    q << B, C, phi;
    return q;
}

KinematicSweep sweep(const SliderCrank& linkage, int states, double omega) {
    return sweep(SliderCrankLinkage(linkage), states, omega);
}

KinematicSweep sweep(const FourBar& linkage, int states, double omega) {
    return sweep(FourBarLinkage(linkage), states, omega);
}

KinematicSweep sweep(const Mechanism& mechanism, int states) {
    if (mechanism.is_four_bar()) return sweep(mechanism.four_bar(), states, mechanism.omega());
    return sweep(mechanism.slider_crank(), states, mechanism.omega());
}

}  // namespace equibal
