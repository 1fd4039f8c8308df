#pragma once
// Independent references for the physics tests: mechanisms that break the paper's symmetries, random design
// vectors, closed-form slider-crank positions, and Newton-Euler on whole links (centre of mass, m r^2 about it).
// Nothing here uses the point masses, the regressor or Davies' network of the core.
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Core>

#include "core/kinematics.hpp"
#include "core/mechanism.hpp"
#include "core/model.hpp"
#include "core/planar.hpp"

namespace equibal::test {

// Everything the paper's case has for free broken at once: O away from the origin, a tilted slide line that
// misses O by 0.07 m, a slider of 0.5 kg and a triangle turned off the link axis.
inline Mechanism offset_mechanism() {
    Mechanism m;
    m.name = "offset";
    m.slider_crank().crank_pivot = {0.1, -0.05};
    const double tilt = 20.0 * std::numbers::pi / 180.0;
    const Vector2d u(std::cos(tilt), std::sin(tilt));
    m.slider_crank().slider_line_direction = 3.0 * u;  // any length: the core normalises it
    m.slider_crank().slider_line_point = m.slider_crank().crank_pivot + 0.07 * rotate90(u) - 0.3 * u;
    m.slider_crank().slider_mass = 0.5;
    m.speed_rpm = 730.0;
    m.triangle_orientation = 0.4;
    return m;
}

// The linkage model of a mechanism and its kinematics over `states` crank angles: what the direct path
// (loads_direct) and the regressor read.
struct Kinematics {
    LinkageModel model;
    KinematicData data;
};
inline Kinematics kinematics_of(const Mechanism& m, int states) {
    LinkageModel model = linkage_model(m);
    KinematicData data = kinematics(model, states);
    return {std::move(model), std::move(data)};
}

// A design vector drawn uniformly inside a box.
inline DesignVector random_design(std::mt19937& rng, const DesignSpace& space = {}) {
    DesignVector z(space.initial.size());
    for (int i = 0; i < z.size(); ++i) z(i) = std::uniform_real_distribution<double>(space.lower(i), space.upper(i))(rng);
    return z;
}

// Distance of O from the slide line, signed.
inline double slide_offset(const Mechanism& m) {
    return cross(m.slider_crank().slide_unit(), m.slider_crank().crank_pivot - m.slider_crank().slider_line_point);
}

// Closed-form positions at crank angle phi: B on the crank circle, C where the circle of radius l2 about B
// meets the slide line, on the side ahead of the foot of B along u.
struct ClosedFormPose {
    Vector2d B, C;
};
inline ClosedFormPose closed_form_pose(const Mechanism& m, double phi) {
    const Vector2d u = m.slider_crank().slide_unit();
    const Vector2d B = m.slider_crank().crank_pivot + m.slider_crank().crank_length * Vector2d(std::cos(phi), std::sin(phi));
    const Vector2d AB = B - m.slider_crank().slider_line_point;
    const double h = cross(u, AB);  // distance of B from the line
    const double t = u.dot(AB) + std::sqrt(m.slider_crank().coupler_length * m.slider_crank().coupler_length - h * h);
    return {B, m.slider_crank().slider_line_point + t * u};
}

// The motion of a rigid link from its first point's motion and the vector d to its second point.
// The angular velocity and acceleration follow from |d| = const: omega = (d x d') / |d|^2, alpha = (d x d'') / |d|^2.
struct RigidLink {
    Vector2d G, vG, aG;   // centre of mass: position, velocity, acceleration
    double omega, alpha;  // angular velocity and acceleration
};
inline RigidLink rigid_link(const Vector2d& origin, const Vector2d& origin_velocity, const Vector2d& origin_acceleration,
                            const Vector2d& d, const Vector2d& d_velocity, const Vector2d& d_acceleration,
                            const Vector2d& centre_local) {
    const double theta = std::atan2(d.y(), d.x());
    const double omega = cross(d, d_velocity) / d.squaredNorm();
    const double alpha = cross(d, d_acceleration) / d.squaredNorm();
    Eigen::Matrix2d R;
    R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
    const Vector2d rho = R * centre_local;  // from the first point to G
    RigidLink link;
    link.G = origin + rho;
    link.vG = origin_velocity + omega * rotate90(rho);
    link.aG = origin_acceleration + alpha * rotate90(rho) - omega * omega * rho;
    link.omega = omega;
    link.alpha = alpha;
    return link;
}

// Newton-Euler on whole links at state j of a sweep, for design z.
struct NewtonEuler {
    RigidLink crank, coupler;
    Vector2d C, vC, aC;               // the slider (a point mass at C)
    double I1, I2;                    // moments of inertia about the centres of mass: m r^2
    std::array<Screw, 3> inertial;    // D'Alembert screw of crank, coupler, slider: -[G x m a + I alpha; m a]
    Screw shaking;                    // the load on the base: minus the total inertial reaction
    double motor_torque;              // from the power balance tau omega = sum (m v . a + I omega alpha)
};
inline NewtonEuler newton_euler(const Mechanism& m, const KinematicSweep& k, int j, const DesignVector& z) {
    using L = SliderCrankLinkage;
    const auto &q = k.q[j], &dq = k.dq[j], &ddq = k.ddq[j];
    const Vector2d O = m.slider_crank().crank_pivot, B = L::B(q), C = L::C(q);
    const Vector2d zero = Vector2d::Zero();
    NewtonEuler ne;
    ne.crank = rigid_link(O, zero, zero, B - O, L::B(dq), L::B(ddq), Vector2d(z(1), z(2)));
    ne.coupler = rigid_link(B, L::B(dq), L::B(ddq), C - B, L::C(dq) - L::B(dq), L::C(ddq) - L::B(ddq),
                            Vector2d(z(4), z(5)));
    ne.C = C;
    ne.vC = L::C(dq);
    ne.aC = L::C(ddq);
    ne.I1 = m.slider_crank().crank_mass * z(0) * z(0);
    ne.I2 = m.slider_crank().coupler_mass * z(3) * z(3);
    auto inertial = [](double mass, double I, const Vector2d& G, const Vector2d& a, double alpha) {
        const Vector2d f = -mass * a;
        return Screw(cross(G, f) - I * alpha, f.x(), f.y());
    };
    ne.inertial = {inertial(m.slider_crank().crank_mass, ne.I1, ne.crank.G, ne.crank.aG, ne.crank.alpha),
                   inertial(m.slider_crank().coupler_mass, ne.I2, ne.coupler.G, ne.coupler.aG, ne.coupler.alpha),
                   inertial(m.slider_crank().slider_mass, 0.0, C, ne.aC, 0.0)};
    // Ground reactions R balance the inertial actions: R + sum inertial = 0; the base carries -R.
    ne.shaking = ne.inertial[0] + ne.inertial[1] + ne.inertial[2];
    const double power = m.slider_crank().crank_mass * ne.crank.vG.dot(ne.crank.aG) + ne.I1 * ne.crank.omega * ne.crank.alpha +
                         m.slider_crank().coupler_mass * ne.coupler.vG.dot(ne.coupler.aG) + ne.I2 * ne.coupler.omega * ne.coupler.alpha +
                         m.slider_crank().slider_mass * ne.vC.dot(ne.aC);
    ne.motor_torque = power / k.omega;
    return ne;
}

// Every joint load from Newton-Euler body by body, not from a network: the coupler's three equations and the
// slider's equation along the slide give the pin forces at B and C; the slider's normal equation gives the
// guide's force; the crank's force and moment equations give O and the motor torque.
struct JointLoadsNE {
    Vector2d O, B, C;  // ground on crank, crank on coupler, coupler on slider [N]
    double normal_force;  // ground on slider, along S u [N]
    double guide_couple;  // ground on slider [N m]: 0 for a point-mass slider whose guide force passes through C
    double motor_torque;  // ground (motor) on crank [N m]
};
inline JointLoadsNE joint_loads_newton_euler(const Mechanism& m, const KinematicSweep& k, int j, const DesignVector& z) {
    using L = SliderCrankLinkage;
    const NewtonEuler ne = newton_euler(m, k, j, z);
    const Vector2d O = m.slider_crank().crank_pivot, B = L::B(k.q[j]), C = ne.C;
    const Vector2d u = m.slider_crank().slide_unit(), n = rotate90(u);
    // Unknowns x = (F_B, F_C). Coupler: F_B - F_C = m2 a_G2; about G2: (B - G2) x F_B - (C - G2) x F_C = I2 alpha2.
    // Slider along u: u . F_C = m3 u . a_C (the guide pushes along n only).
    const Vector2d G2 = ne.coupler.G;
    const Vector2d f2 = m.slider_crank().coupler_mass * ne.coupler.aG;
    Eigen::Matrix4d A;
    Eigen::Vector4d b;
    A << 1, 0, -1, 0,
         0, 1, 0, -1,
         -(B - G2).y(), (B - G2).x(), (C - G2).y(), -(C - G2).x(),
         0, 0, u.x(), u.y();
    b << f2.x(), f2.y(), ne.I2 * ne.coupler.alpha, m.slider_crank().slider_mass * u.dot(ne.aC);
    const Eigen::Vector4d x = A.fullPivLu().solve(b);
    JointLoadsNE r;
    r.B = x.head<2>();
    r.C = x.tail<2>();
    r.normal_force = n.dot(m.slider_crank().slider_mass * ne.aC - r.C);
    r.guide_couple = 0.0;
    // Crank: F_O - F_B = m1 a_G1; about O: tau_M + (B - O) x (-F_B) = (G1 - O) x m1 a_G1 + I1 alpha1.
    const Vector2d f1 = m.slider_crank().crank_mass * ne.crank.aG;
    r.O = f1 + r.B;
    r.motor_torque = cross(ne.crank.G - O, f1) + ne.I1 * ne.crank.alpha + cross(B - O, r.B);
    return r;
}

// The largest absolute value in a curve: its scale.
template <class Curve>
double peak_of(const Curve& values) {
    double p = 0.0;
    for (const auto& v : values) p = std::max(p, std::abs(v));
    return p;
}

}  // namespace equibal::test
