#include "equimomental.hpp"

#include <cmath>
#include <numbers>

namespace equibal {

std::array<PointMass, 3> equimomental_triangle(const LinkInertia& link, double orientation) {
    std::array<PointMass, 3> masses;
    for (int k = 0; k < 3; ++k) {
        const double angle = orientation + 2.0 * std::numbers::pi * k / 3.0;
        // q_k = sqrt2 (cos, sin) scaled by s = r / sqrt2: a vertex at distance r from the centre.
        const Vector2d q = std::numbers::sqrt2 * Vector2d(std::cos(angle), std::sin(angle));
        const double s = link.radius / std::numbers::sqrt2;
        masses[k] = {link.mass / 3.0, link.centre + s * q};
    }
    return masses;
}

Eigen::Matrix3d pseudo_inertia(const std::array<PointMass, 3>& masses, const Vector2d& centre) {
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    for (const PointMass& pm : masses) {
        const Eigen::Vector3d p((pm.position - centre).x(), (pm.position - centre).y(), 1.0);
        E += pm.mass * p * p.transpose();
    }
    return E;
}

Eigen::Vector3d inertial_parameters(const LinkInertia& link) {
    const double m = link.mass;
    const Vector2d& c = link.centre;
    return {m * c.x(), m * c.y(), m * (link.radius * link.radius + c.squaredNorm())};
}

Vector2d LinkMotion::point(const Vector2d& local) const {
    return origin + (local.x() * axis + local.y() * rotate90(axis)) / length;
}

Vector2d LinkMotion::acceleration(const Vector2d& local) const {
    return origin_acceleration + (local.x() * axis_acceleration + local.y() * rotate90(axis_acceleration)) / length;
}

Screw inertial_screw(const std::array<PointMass, 3>& masses, const LinkMotion& motion) {
    Screw s = Screw::Zero();
    for (const PointMass& pm : masses) {
        const Vector2d p = motion.point(pm.position);
        const Vector2d a = motion.acceleration(pm.position);
        // (S p)^T a = p x a (Eq. 2)
        s -= pm.mass * force_screw(p, a);
    }
    return s;
}

Eigen::Matrix<double, 3, 4> inertial_screw_regressor(const LinkMotion& motion) {
    // Sum over the masses of -[p x a; a] with p = r_i + (x d + y S d)/l, a = ddr_i + (x dd + y S dd)/l.
    // The force is linear in (m, m x, m y). In the moment, the x y terms cancel (d x S dd + S d x dd = 0) and
    // x^2 and y^2 share the factor d x dd, so it is linear in (m, m x, m y, sum m (x^2 + y^2)).
    const Vector2d& ri = motion.origin;
    const Vector2d& d = motion.axis;
    const Vector2d& ai = motion.origin_acceleration;
    const Vector2d& ad = motion.axis_acceleration;
    const double l = motion.length;
    Eigen::Matrix<double, 3, 4> W;
    W.col(0) = -force_screw(ri, ai);
    W.col(1) = -Screw(cross(ri, ad) + cross(d, ai), ad.x(), ad.y()) / l;
    const Vector2d Sad = rotate90(ad);
    W.col(2) = -Screw(cross(ri, Sad) + cross(rotate90(d), ai), Sad.x(), Sad.y()) / l;
    W.col(3) = -Screw(cross(d, ad) / (l * l), 0.0, 0.0);
    return W;
}

}  // namespace equibal
