#pragma once
// Equimomental systems of three equal point masses for a planar link (Sec. 2), and the inertial screw
// of such a link (Eq. 2), both directly from the point masses and in its linear-in-parameters form.
#include <array>

#include <Eigen/Core>

#include "planar.hpp"

namespace equibal {

// A link's inertia in its own frame (x axis from its first joint to its second).
struct LinkInertia {
    double mass;      // m [kg]
    Vector2d centre;  // centre of mass (xC, yC) [m]
    double radius;    // r: radius of gyration about the axis normal to the plane [m]
};

struct PointMass {
    double mass;        // [kg]
    Vector2d position;  // in the link frame [m]
};

// Three masses m/3 at the vertices of an equilateral triangle of circumradius r centred on the centre of
// mass: the paper's D = diag(r/sqrt2, r/sqrt2, 1) applied to the unit triangle of circumradius sqrt2 (Fig. 1).
// `orientation` turns the triangle about its centre [rad]; it is free: no result depends on it.
std::array<PointMass, 3> equimomental_triangle(const LinkInertia& link, double orientation);

// The pseudo-inertia matrix E = sum m_k p~_k p~_k^T about the centre of mass, p~ = (p - G, 1). For an
// equimomental triangle it is m diag(r^2/2, r^2/2, 1).
Eigen::Matrix3d pseudo_inertia(const std::array<PointMass, 3>& masses, const Vector2d& centre);

// The planar inertial parameters pi = (m xC, m yC, m (r^2 + xC^2 + yC^2)): first moments and the polar
// moment of inertia about the link's first joint. The inertial screw is linear in them (docs/method.md).
Eigen::Vector3d inertial_parameters(const LinkInertia& link);

// The motion of a link in natural coordinates: its first point r_i, the vector d = r_j - r_i to its
// second point, and their accelerations. A point (x, y) of the link frame is r_i + (x d + y S d) / l.
struct LinkMotion {
    Vector2d origin;               // r_i [m]
    Vector2d axis;                 // d = r_j - r_i [m]
    Vector2d origin_acceleration;  // ddr_i [m/s^2]
    Vector2d axis_acceleration;    // ddr_j - ddr_i [m/s^2]
    double length;                 // l = |d| [m]

    Vector2d point(const Vector2d& local) const;
    // Linear in the natural coordinates' accelerations: no angular velocity needed (docs/method.md).
    Vector2d acceleration(const Vector2d& local) const;
};

// Eq. 2: the inertial (D'Alembert) screw -sum m_k [p_k x a_k; a_k] of a set of point masses on a link.
Screw inertial_screw(const std::array<PointMass, 3>& masses, const LinkMotion& motion);

// The same screw as W * [m; pi]: the 3 x 4 matrix W depends only on the motion. Exact for any set of
// point masses whose second moment about the centre is isotropic, as an equimomental triangle's is.
Eigen::Matrix<double, 3, 4> inertial_screw_regressor(const LinkMotion& motion);

}  // namespace equibal
