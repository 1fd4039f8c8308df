#pragma once
// An independent reference of the planar four-bar linkage O-B-C-D for the solver's tests: closed-form
// positions, velocities and accelerations, Newton-Euler on whole links for the joint loads, and the shaking
// screw. It shares no code with src/core (no natural coordinates, no point masses, no Davies network), so
// that an error in the solver cannot be repeated here and cancel out in a comparison.
//
// Conventions (the solver follows them exactly):
// - Ground pivots O and D. Crank OB (l1) turns counter-clockwise at constant omega > 0; phi is the absolute
//   angle of O->B from +x. Coupler BC (l2), rocker DC (l3).
// - Assembly: open when cross(D - B, C - B) > 0 (C left of the directed line B->D), crossed when < 0.
// - Link frames: origin at the first joint, x towards the second: crank O->B, coupler B->C, rocker D->C.
//   The centre of mass is (xC, yC) in that frame; r is the radius of gyration about it (I_G = m r^2).
// - Screws are [moment about the global origin (counter-clockwise +), fx, fy].
// - Joint forces: fO ground on crank, fB crank on coupler, fC coupler on rocker, fD ground on rocker;
//   motor_torque is the couple of the ground (motor) on the crank.
// - The shaking screw is the load the moving links put on the base: -(fO at O + fD at D + motor couple).
// Gravity is ignored: the linkage moves in a horizontal plane.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Dense>

namespace equibal::test::four_bar {

struct Geometry {
    Eigen::Vector2d O, D;  // ground pivots of the crank and of the rocker [m]
    double l1, l2, l3;     // crank OB, coupler BC, rocker DC [m]
    bool open;             // assembly branch: cross(D - B, C - B) > 0
};

struct Link {
    double mass;    // [kg]
    double r;       // radius of gyration about the centre of mass [m]
    double xC, yC;  // centre of mass in the link's frame (first joint, x towards the second) [m]
};

// Everything at one crank angle.
struct State {
    Eigen::Vector2d B, C;                        // joint positions
    Eigen::Vector2d vB, vC, aB, aC;              // their velocities and accelerations
    double theta2, theta3, w2, w3, al2, al3;     // coupler and rocker: absolute angle, its first and second
                                                 // time derivatives (the crank's are phi, omega, 0)
    std::array<Eigen::Vector2d, 3> G, vG, aG;    // centres of mass of crank, coupler, rocker and their motion
    Eigen::Vector2d fO, fB, fC, fD;              // joint forces (conventions above) [N]
    double motor_torque;                         // [N m]
    Eigen::Vector3d shaking;                     // [moment about the origin, fx, fy] on the base
    double kinetic_energy, kinetic_energy_rate;  // T and dT/dt
};

// a x b, the z component of the 3-D cross product.
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
// S a: a turned by +90 degrees. For a point fixed on a link, d/dt (P - origin) = w S (P - origin).
inline Eigen::Vector2d perp(const Eigen::Vector2d& a) { return {-a.y(), a.x()}; }

inline double ground_length(const Geometry& g) { return (g.D - g.O).norm(); }

// Whether the crank can make full turns. Over a turn, |D - B| sweeps [|l0 - l1|, l0 + l1] (l0 = |OD|);
// the dyad B-C-D closes only while |D - B| lies in [|l2 - l3|, l2 + l3], and passes its dead (folded or
// stretched) positions, where the branch is lost, on the boundary. So the crank turns fully and smoothly
// iff the first interval is strictly inside the second: Grashof's condition with the crank or the ground
// shortest (crank-rocker or drag link). Otherwise, by Grashof's rule (shortest s, longest l, others p, q):
// s + l = p + q a change-point linkage (it reaches a flat, uncertain configuration); s + l < p + q a Grashof
// linkage whose crank only rocks (double-rocker, or rocker-crank where the rocker turns); s + l > p + q a
// non-Grashof triple rocker, in which no link turns fully.
enum class CrankMobility { CrankRotates, ChangePoint, CrankCannotTurn, NonGrashof };

inline CrankMobility crank_mobility(const Geometry& g, double relative_tolerance = 1e-12) {
    const double l0 = ground_length(g);
    const double tolerance = relative_tolerance * (l0 + g.l1 + g.l2 + g.l3);
    const double reach_min = std::abs(g.l2 - g.l3), reach_max = g.l2 + g.l3;
    if (std::abs(l0 - g.l1) > reach_min + tolerance && l0 + g.l1 < reach_max - tolerance)
        return CrankMobility::CrankRotates;
    std::array<double, 4> lengths{l0, g.l1, g.l2, g.l3};
    std::sort(lengths.begin(), lengths.end());
    const double grashof = lengths[0] + lengths[3] - lengths[1] - lengths[2];
    if (std::abs(grashof) <= tolerance) return CrankMobility::ChangePoint;
    return grashof < 0 ? CrankMobility::CrankCannotTurn : CrankMobility::NonGrashof;
}

// The positions of B and C at crank angle phi, in closed form: B on the crank circle; C where the circles
// |C - B| = l2 and |C - D| = l3 meet, on the side of B->D the assembly asks for. Throws where the dyad
// cannot close (|D - B| outside [|l2 - l3|, l2 + l3]).
struct Pose {
    Eigen::Vector2d B, C;
};
inline Pose pose(const Geometry& g, double phi) {
    Pose p;
    p.B = g.O + g.l1 * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d BD = g.D - p.B;
    const double s = BD.norm();
    // Foot of C on the line B->D at distance a from B, and C at height h off it (law of cosines).
    const double a = (g.l2 * g.l2 - g.l3 * g.l3 + s * s) / (2.0 * s);
    const double h2 = g.l2 * g.l2 - a * a;
    if (!(s > 0.0) || !(h2 >= 0.0)) throw std::domain_error("four_bar::pose: the linkage cannot be assembled at this crank angle");
    const Eigen::Vector2d u = BD / s;
    const double side = g.open ? 1.0 : -1.0;  // cross(u, S u) = +1: +h puts C on the left of B->D
    p.C = p.B + a * u + side * std::sqrt(h2) * perp(u);
    return p;
}

inline Eigen::Vector2d rotate(double angle, const Eigen::Vector2d& v) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The state at crank angle phi, for the links {crank, coupler, rocker} and crank speed omega.
inline State solve(const Geometry& g, const std::array<Link, 3>& links, double omega, double phi) {
    State st;
    const Pose p = pose(g, phi);
    st.B = p.B;
    st.C = p.C;
    const Eigen::Vector2d OB = st.B - g.O, BC = st.C - st.B, DC = st.C - g.D;
    st.theta2 = std::atan2(BC.y(), BC.x());
    st.theta3 = std::atan2(DC.y(), DC.x());

    // Velocities. The crank turns about O at omega; the loop B + BC = C = D + DC differentiated gives
    // vB + w2 S BC = w3 S DC, two equations for w2 and w3.
    st.vB = omega * perp(OB);
    Eigen::Matrix2d loop;
    loop.col(0) = perp(BC);
    loop.col(1) = -perp(DC);
    // Its determinant is cross(BC, DC) (up to sign): zero only at the dyad's dead positions.
    const Eigen::Vector2d w = loop.partialPivLu().solve(-st.vB);
    st.w2 = w(0);
    st.w3 = w(1);
    st.vC = st.w3 * perp(DC);

    // Accelerations: constant omega gives aB = -omega^2 OB; the loop differentiated twice,
    // aB + al2 S BC - w2^2 BC = al3 S DC - w3^2 DC, is linear in al2, al3 with the same matrix.
    st.aB = -omega * omega * OB;
    const Eigen::Vector2d al = loop.partialPivLu().solve(-st.aB + st.w2 * st.w2 * BC - st.w3 * st.w3 * DC);
    st.al2 = al(0);
    st.al3 = al(1);
    st.aC = st.al3 * perp(DC) - st.w3 * st.w3 * DC;

    // Centres of mass: G = P + R(theta) (xC, yC); rigid-body velocity and acceleration about the origin P.
    const std::array<Eigen::Vector2d, 3> origin{g.O, st.B, g.D};
    const std::array<Eigen::Vector2d, 3> v_origin{Eigen::Vector2d::Zero(), st.vB, Eigen::Vector2d::Zero()};
    const std::array<Eigen::Vector2d, 3> a_origin{Eigen::Vector2d::Zero(), st.aB, Eigen::Vector2d::Zero()};
    const std::array<double, 3> angle{phi, st.theta2, st.theta3}, rate{omega, st.w2, st.w3}, accel{0.0, st.al2, st.al3};
    std::array<double, 3> inertia{};
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d rho = rotate(angle[i], Eigen::Vector2d(links[i].xC, links[i].yC));
        st.G[i] = origin[i] + rho;
        st.vG[i] = v_origin[i] + rate[i] * perp(rho);
        st.aG[i] = a_origin[i] + accel[i] * perp(rho) - rate[i] * rate[i] * rho;
        inertia[i] = links[i].mass * links[i].r * links[i].r;
    }

    // Newton-Euler, link by link, in x = (fO, fB, fC, fD, motor_torque). Each link: the sum of the forces
    // on it is m a_G; the sum of the moments about G is I_G alpha. A force f at P has moment (P - G) x f
    // about G, linear in f with coefficients (-(P - G).y, (P - G).x).
    Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Zero();
    Eigen::Matrix<double, 9, 1> b;
    enum { kO = 0, kB = 2, kC = 4, kD = 6, kM = 8 };
    auto force = [&](int row, int unknown, double sign) {
        A(row, unknown) += sign;
        A(row + 1, unknown + 1) += sign;
    };
    auto moment = [&](int row, int unknown, double sign, const Eigen::Vector2d& arm) {
        A(row, unknown) += -sign * arm.y();
        A(row, unknown + 1) += sign * arm.x();
    };
    // Crank: fO at O, -fB at B (the coupler's reaction), the motor couple.
    force(0, kO, 1.0);
    force(0, kB, -1.0);
    moment(2, kO, 1.0, g.O - st.G[0]);
    moment(2, kB, -1.0, st.B - st.G[0]);
    A(2, kM) = 1.0;
    // Coupler: fB at B, -fC at C.
    force(3, kB, 1.0);
    force(3, kC, -1.0);
    moment(5, kB, 1.0, st.B - st.G[1]);
    moment(5, kC, -1.0, st.C - st.G[1]);
    // Rocker: fC at C, fD at D.
    force(6, kC, 1.0);
    force(6, kD, 1.0);
    moment(8, kC, 1.0, st.C - st.G[2]);
    moment(8, kD, 1.0, g.D - st.G[2]);
    for (int i = 0; i < 3; ++i) {
        b.segment<2>(3 * i) = links[i].mass * st.aG[i];
        b(3 * i + 2) = inertia[i] * accel[i];
    }
    const Eigen::Matrix<double, 9, 1> x = A.partialPivLu().solve(b);
    st.fO = x.segment<2>(kO);
    st.fB = x.segment<2>(kB);
    st.fC = x.segment<2>(kC);
    st.fD = x.segment<2>(kD);
    st.motor_torque = x(kM);

    // The base carries the opposite of what it applies: -fO at O, -fD at D and the motor's reaction couple.
    const Eigen::Vector2d base_force = -(st.fO + st.fD);
    st.shaking << -(cross(g.O, st.fO) + cross(g.D, st.fD) + st.motor_torque), base_force.x(), base_force.y();

    st.kinetic_energy = 0.0;
    st.kinetic_energy_rate = 0.0;
    for (int i = 0; i < 3; ++i) {
        st.kinetic_energy += 0.5 * links[i].mass * st.vG[i].squaredNorm() + 0.5 * inertia[i] * rate[i] * rate[i];
        st.kinetic_energy_rate += links[i].mass * st.vG[i].dot(st.aG[i]) + inertia[i] * rate[i] * accel[i];
    }
    return st;
}

// Berkof and Lowen's complete shaking-force balance (1969). With p_i = xC_i + j yC_i (link i's frame) and
// e_i = exp(j angle_i), the total mass centre is
//   M G = m1 (O + p1 e1) + m2 (B + p2 e2) + m3 (D + p3 e3),   B = O + l1 e1.
// The loop O + l1 e1 + l2 e2 = D + l3 e3 gives e2 = (D - O + l3 e3 - l1 e1) / l2; substituted,
//   M G = const + [m1 p1 + m2 l1 - m2 (l1 / l2) p2] e1 + [m3 p3 + m2 (l3 / l2) p2] e3.
// e1 and e3 vary independently over a turn, so G stands still, and the shaking force -M aG vanishes, iff
//   m1 p1 = m2 (l1 / l2) (p2 - l2)   and   m3 p3 = -m2 (l3 / l2) p2.
// In these frames (crank O->B, coupler B->C, rocker D->C) this is the textbook form, without correction.
// The stationary mass centre is then M G = (m1 + m2) O + m3 D + m2 (p2 / l2) (D - O).
inline std::complex<double> centre_of(const Link& link) { return {link.xC, link.yC}; }

// The crank's and the rocker's centres of mass that balance the shaking force for a given coupler centre
// p2 = (xC2, yC2); masses {m1, m2, m3} and radii of gyration {r1, r2, r3} are the caller's.
inline std::array<Link, 3> berkof_lowen_design(const Geometry& g, const std::array<double, 3>& masses,
                                               const Eigen::Vector2d& coupler_centre, const std::array<double, 3>& radii) {
    const std::complex<double> p2(coupler_centre.x(), coupler_centre.y());
    const std::complex<double> p1 = masses[1] * (g.l1 / g.l2) * (p2 - g.l2) / masses[0];
    const std::complex<double> p3 = -masses[1] * (g.l3 / g.l2) * p2 / masses[2];
    return {Link{masses[0], radii[0], p1.real(), p1.imag()}, Link{masses[1], radii[1], p2.real(), p2.imag()},
            Link{masses[2], radii[2], p3.real(), p3.imag()}};
}

// The two conditions' residuals [kg m], as 2-vectors (real, imaginary):
// crank = m1 p1 - m2 (l1 / l2) (p2 - l2), rocker = m3 p3 + m2 (l3 / l2) p2.
struct BerkofLowenResiduals {
    Eigen::Vector2d crank, rocker;
};
inline BerkofLowenResiduals berkof_lowen_residuals(const Geometry& g, const std::array<Link, 3>& links) {
    const std::complex<double> p1 = centre_of(links[0]), p2 = centre_of(links[1]), p3 = centre_of(links[2]);
    const std::complex<double> crank = links[0].mass * p1 - links[1].mass * (g.l1 / g.l2) * (p2 - g.l2);
    const std::complex<double> rocker = links[2].mass * p3 + links[1].mass * (g.l3 / g.l2) * p2;
    return {{crank.real(), crank.imag()}, {rocker.real(), rocker.imag()}};
}

// Whether both residuals are within relative_tolerance of the scale (m1 + m2 + m3) max(l1, l2, l3).
inline bool satisfies_berkof_lowen(const Geometry& g, const std::array<Link, 3>& links, double relative_tolerance = 1e-12) {
    const BerkofLowenResiduals res = berkof_lowen_residuals(g, links);
    const double scale = (links[0].mass + links[1].mass + links[2].mass) * std::max({g.l1, g.l2, g.l3});
    return res.crank.norm() <= relative_tolerance * scale && res.rocker.norm() <= relative_tolerance * scale;
}

}  // namespace equibal::test::four_bar
