// Equimomental triangles (Sec. 2) and the inertial screw of Eq. 2: the moments the three point masses must
// reproduce, and the linear-in-parameters form against the point masses and against Newton-Euler.
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "core/equimomental.hpp"
#include "support.hpp"

using equibal::LinkInertia;
using equibal::LinkMotion;
using equibal::PointMass;
using equibal::Screw;
using equibal::Vector2d;
using equibal::test::AllClose;

namespace {

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

LinkInertia random_link(std::mt19937& rng) {
    return {uniform(rng, 0.1, 10.0), Vector2d(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)), uniform(rng, 0.01, 0.8)};
}

// Any motion of a link of length l: random first point, direction, and accelerations. The regressor is an
// algebraic identity, so the accelerations need not be those of a rigid motion.
LinkMotion random_motion(std::mt19937& rng) {
    const double l = uniform(rng, 0.1, 1.0), theta = uniform(rng, -std::numbers::pi, std::numbers::pi);
    const Vector2d d = l * Vector2d(std::cos(theta), std::sin(theta));
    return {Vector2d(uniform(rng, -1, 1), uniform(rng, -1, 1)), d,
            Vector2d(uniform(rng, -300, 300), uniform(rng, -300, 300)),
            Vector2d(uniform(rng, -300, 300), uniform(rng, -300, 300)), l};
}

// A rigid motion: the link turns at omega with angular acceleration alpha, so d'' = alpha S d - omega^2 d.
struct RigidMotion {
    LinkMotion motion;
    double theta, omega, alpha;
};
RigidMotion random_rigid_motion(std::mt19937& rng) {
    const double l = uniform(rng, 0.1, 1.0), theta = uniform(rng, -std::numbers::pi, std::numbers::pi);
    const double omega = uniform(rng, -60, 60), alpha = uniform(rng, -2000, 2000);
    const Vector2d d = l * Vector2d(std::cos(theta), std::sin(theta));
    const Vector2d dd = alpha * equibal::rotate90(d) - omega * omega * d;
    return {{Vector2d(uniform(rng, -1, 1), uniform(rng, -1, 1)), d,
             Vector2d(uniform(rng, -300, 300), uniform(rng, -300, 300)), dd, l},
            theta, omega, alpha};
}

Eigen::Vector4d mass_and_parameters(const LinkInertia& link) {
    Eigen::Vector4d v;
    v << link.mass, equibal::inertial_parameters(link);
    return v;
}

}  // namespace

TEST_CASE("an equimomental triangle: mass, centre, isotropic second moment, vertices at distance r", "[equimomental]") {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 200; ++trial) {
        const LinkInertia link = random_link(rng);
        const double orientation = uniform(rng, -10.0, 10.0);
        const auto masses = equibal::equimomental_triangle(link, orientation);
        const double m = link.mass, r = link.radius;
        const Vector2d& G = link.centre;

        double total = 0.0, polar = 0.0;
        Vector2d first = Vector2d::Zero();
        Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
        for (const PointMass& pm : masses) {
            total += pm.mass;
            first += pm.mass * pm.position;
            const Vector2d rho = pm.position - G;
            second += pm.mass * rho * rho.transpose();
            polar += pm.mass * rho.squaredNorm();
            CHECK(pm.mass == Approx(m / 3.0).epsilon(1e-15));
            CHECK((pm.position - G).norm() == Approx(r).epsilon(1e-12));  // every vertex on the circle of radius r
        }
        CHECK(total == Approx(m).epsilon(1e-14));
        CHECK_THAT(first, AllClose(Vector2d(m * G), 1e-12 * m, 1e-12));
        CHECK_THAT(second, AllClose(Eigen::Matrix2d(0.5 * m * r * r * Eigen::Matrix2d::Identity()), 1e-12 * m * r * r));
        CHECK(polar == Approx(m * r * r).epsilon(1e-12));  // r is the radius of gyration about the normal axis

        // The core's pseudo-inertia matrix: m diag(r^2/2, r^2/2, 1), and the same as summed here.
        const Eigen::Matrix3d E = equibal::pseudo_inertia(masses, G);
        const Eigen::Matrix3d expected = m * Eigen::Vector3d(r * r / 2, r * r / 2, 1.0).asDiagonal().toDenseMatrix();
        CHECK_THAT(E, AllClose(expected, 1e-12 * m * r * r, 1e-12));
        CHECK_THAT(Eigen::Matrix2d(E.topLeftCorner<2, 2>()), AllClose(second, 1e-14 * m * r * r, 1e-12));
    }
    // The vertices: an equilateral triangle turned by the orientation.
    for (int trial = 0; trial < 50; ++trial) {
        const LinkInertia link = random_link(rng);
        const double g = uniform(rng, -4.0, 4.0);
        const auto masses = equibal::equimomental_triangle(link, g);
        for (int k = 0; k < 3; ++k) {
            // Sides of length sqrt3 r, and vertex k at angle g + 2 pi k / 3 about the centre (docs/method.md).
            CHECK((masses[k].position - masses[(k + 1) % 3].position).norm() == Approx(std::sqrt(3.0) * link.radius).epsilon(1e-12));
            const double angle = g + 2.0 * std::numbers::pi * k / 3.0;
            const Vector2d expected = link.centre + link.radius * Vector2d(std::cos(angle), std::sin(angle));
            CHECK_THAT(masses[k].position, AllClose(expected, 1e-14));
        }
    }
}

TEST_CASE("inertial parameters are the first moments and the polar moment about the first joint", "[equimomental]") {
    std::mt19937 rng(13);
    for (int trial = 0; trial < 100; ++trial) {
        const LinkInertia link = random_link(rng);
        const Eigen::Vector3d pi = equibal::inertial_parameters(link);
        const double m = link.mass, x = link.centre.x(), y = link.centre.y(), r = link.radius;
        CHECK_THAT(pi, AllClose(Eigen::Vector3d(m * x, m * y, m * (r * r + x * x + y * y)), 0.0, 1e-15));
        // The same from the point masses: sum m_k p_k and sum m_k |p_k|^2 in the link frame (parallel axes).
        Vector2d first = Vector2d::Zero();
        double polar = 0.0;
        for (const PointMass& pm : equibal::equimomental_triangle(link, uniform(rng, 0.0, 7.0))) {
            first += pm.mass * pm.position;
            polar += pm.mass * pm.position.squaredNorm();
        }
        CHECK_THAT(pi, AllClose(Eigen::Vector3d(first.x(), first.y(), polar), 1e-12 * m, 1e-12));
    }
}

TEST_CASE("Eq. 2 from the point masses equals the regressor times [m, pi] for any motion", "[equimomental]") {
    // A point and its acceleration first: p = r_i + (x d + y S d) / l, the link's x axis from point i to point j.
    const LinkMotion hand{Vector2d(1.0, 2.0), Vector2d(0.0, 0.5), Vector2d(3.0, -1.0), Vector2d(-2.0, 4.0), 0.5};
    CHECK_THAT(hand.point(Vector2d(0.5, 0.0)), AllClose(Vector2d(1.0, 2.5), 1e-15));  // the second point
    CHECK_THAT(hand.point(Vector2d(0.1, 0.2)), AllClose(Vector2d(0.8, 2.1), 1e-15));  // y to the left of the axis
    CHECK_THAT(hand.acceleration(Vector2d(0.5, 0.0)), AllClose(Vector2d(1.0, 3.0), 1e-14));  // ddr_j
    // a = ddr_i + (x dd + y S dd) / l = (3, -1) + 0.2 (-2, 4) + 0.4 (-4, -2)
    CHECK_THAT(hand.acceleration(Vector2d(0.1, 0.2)), AllClose(Vector2d(1.0, -1.0), 1e-14));

    std::mt19937 rng(14);
    for (int trial = 0; trial < 300; ++trial) {
        const LinkInertia link = random_link(rng);
        const LinkMotion motion = random_motion(rng);
        const Screw direct = equibal::inertial_screw(equibal::equimomental_triangle(link, uniform(rng, 0.0, 7.0)), motion);
        const Screw regressed = equibal::inertial_screw_regressor(motion) * mass_and_parameters(link);
        // Terms cancel in the sum, so measure against the size of the terms: m a (|r_i| + l).
        const double scale = link.mass * (motion.origin_acceleration.norm() + motion.axis_acceleration.norm()) *
                             (1.0 + motion.origin.norm() + motion.length);
        CHECK_THAT(regressed, AllClose(direct, 1e-12 * scale, 1e-12));
    }
}

TEST_CASE("Eq. 2 on a rigid motion is Newton-Euler on the whole link, with I = m r^2 about G", "[equimomental]") {
    std::mt19937 rng(15);
    for (int trial = 0; trial < 300; ++trial) {
        const LinkInertia link = random_link(rng);
        const RigidMotion rm = random_rigid_motion(rng);
        const LinkMotion& mo = rm.motion;
        // G in the world, and its acceleration from the rigid-body formula (this one needs omega).
        const Vector2d rho = Eigen::Rotation2Dd(rm.theta) * link.centre;
        const Vector2d G = mo.origin + rho;
        const Vector2d aG = mo.origin_acceleration + rm.alpha * equibal::rotate90(rho) - rm.omega * rm.omega * rho;
        const double I = link.mass * link.radius * link.radius;
        const Vector2d f = -link.mass * aG;
        const Screw newton_euler(equibal::cross(G, f) - I * rm.alpha, f.x(), f.y());

        const Screw direct = equibal::inertial_screw(equibal::equimomental_triangle(link, uniform(rng, 0.0, 7.0)), mo);
        const Screw regressed = equibal::inertial_screw_regressor(mo) * mass_and_parameters(link);
        const double scale = link.mass * (mo.origin_acceleration.norm() + mo.axis_acceleration.norm()) *
                             (1.0 + mo.origin.norm() + mo.length);
        CHECK_THAT(direct, AllClose(newton_euler, 1e-12 * scale, 1e-11));
        CHECK_THAT(regressed, AllClose(newton_euler, 1e-12 * scale, 1e-11));
    }
}

TEST_CASE("the triangle's orientation does not change the inertial screw", "[equimomental]") {
    std::mt19937 rng(16);
    for (int trial = 0; trial < 100; ++trial) {
        const LinkInertia link = random_link(rng);
        const LinkMotion motion = random_motion(rng);
        const Screw reference = equibal::inertial_screw(equibal::equimomental_triangle(link, 0.0), motion);
        const double scale = link.mass * (motion.origin_acceleration.norm() + motion.axis_acceleration.norm()) *
                             (1.0 + motion.origin.norm() + motion.length);
        for (double g : {0.3, 1.0, 2.0 * std::numbers::pi / 3.0, 2.5, -4.0}) {
            const Screw turned = equibal::inertial_screw(equibal::equimomental_triangle(link, g), motion);
            CHECK_THAT(turned, AllClose(reference, 1e-12 * scale, 1e-12));
        }
    }
}
