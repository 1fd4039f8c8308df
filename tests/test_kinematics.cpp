// Kinematics in natural coordinates (Eq. 3-4): positions against the closed form, velocities and
// accelerations against finite differences, for the paper's case and for an offset, tilted, shifted linkage.
#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "core/kinematics.hpp"
#include "newton_euler.hpp"
#include "support.hpp"

using equibal::KinematicSweep;
using equibal::Mechanism;
using equibal::SliderCrankLinkage;
using equibal::Vector2d;
using equibal::test::AllClose;
using L = SliderCrankLinkage;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The largest |component| of a vector-valued curve over a sweep.
double curve_scale(const std::vector<L::Coordinates>& curve) {
    double s = 0.0;
    for (const auto& v : curve) s = std::max(s, v.head<4>().lpNorm<Eigen::Infinity>());
    return s;
}

}  // namespace

TEST_CASE("every state satisfies Eq. 3: |BC| = l2, C on the slide line, B on the crank circle", "[kinematics]") {
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 361);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 361);
        REQUIRE(k.size() == 361);
        const Vector2d u = m.slider_crank().slider_line_direction.normalized();
        for (int j = 0; j < k.size(); ++j) {
            const Vector2d B = L::B(k.q[j]), C = L::C(k.q[j]);
            const double phi = k.q[j](4);
            CHECK(phi == Approx(kTwoPi * j / 360.0).margin(1e-14));
            CHECK(k.crank_angle[j] == phi);
            CHECK((C - B).norm() == Approx(m.slider_crank().coupler_length).epsilon(1e-12));
            CHECK(std::abs(equibal::cross(C - m.slider_crank().slider_line_point, u)) < 1e-12);
            CHECK_THAT(Vector2d(B - m.slider_crank().crank_pivot),
                       AllClose(Vector2d(m.slider_crank().crank_length * Vector2d(std::cos(phi), std::sin(phi))), 1e-12));
            // The same through the core's own residual.
            L::Residual Phi;
            L::Jacobian J;
            SliderCrankLinkage(m.slider_crank()).evaluate(k.q[j], Phi, J);
            CHECK(Phi.lpNorm<Eigen::Infinity>() < 1e-12);
            // The slider is ahead of B along the slide: the branch the sweep is meant to follow.
            CHECK(u.dot(C - B) > 0.0);
        }
    }
}

TEST_CASE("positions match the closed form: x_C = l1 cos phi + sqrt(l2^2 - l1^2 sin^2 phi) in the paper's case",
          "[kinematics][paper]") {
    const Mechanism paper;
    const double l1 = paper.slider_crank().crank_length, l2 = paper.slider_crank().coupler_length;
    const KinematicSweep k = equibal::sweep(paper, 721);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(paper, 721);
    for (int j = 0; j < k.size(); ++j) {
        const double phi = k.crank_angle[j];
        const double s = std::sin(phi);
        CHECK(L::C(k.q[j]).x() == Approx(l1 * std::cos(phi) + std::sqrt(l2 * l2 - l1 * l1 * s * s)).margin(1e-12));
        CHECK(std::abs(L::C(k.q[j]).y()) < 1e-12);
        CHECK_THAT(L::B(k.q[j]), AllClose(Vector2d(l1 * std::cos(phi), l1 * s), 1e-12));
    }
    // Dead centres: C at l1 + l2 at phi = 0 and at l2 - l1 at phi = 180 deg.
    CHECK(L::C(k.q[0]).x() == Approx(0.65).margin(1e-13));
    CHECK(L::C(k.q[360]).x() == Approx(0.15).margin(1e-13));

    // The offset linkage: the intersection of the circle of radius l2 about B with the slide line.
    const Mechanism offset = equibal::test::offset_mechanism();
    const KinematicSweep ko = equibal::sweep(offset, 361);
    const equibal::test::Kinematics ko_linkage = equibal::test::kinematics_of(offset, 361);
    for (int j = 0; j < ko.size(); ++j) {
        const auto pose = equibal::test::closed_form_pose(offset, ko.crank_angle[j]);
        CHECK_THAT(L::B(ko.q[j]), AllClose(pose.B, 1e-12));
        CHECK_THAT(L::C(ko.q[j]), AllClose(pose.C, 1e-12));
    }
}

TEST_CASE("coarse sweeps stay on the assembly branch the crank turns on, slider ahead of B", "[kinematics]") {
    // A crank turn cannot switch a slider-crank with l2 > l1 + offset to its other assembly mode (u . (C - B)
    // = sqrt(l2^2 - h^2) > 0 throughout), so every state, however few, must be the closed-form one. Mechanism
    // files accept states >= 3.
    Mechanism short_coupler;  // l2 not far above l1: hard for a predictor over a coarse step
    short_coupler.name = "short coupler";
    short_coupler.slider_crank().coupler_length = 0.26;
    Mechanism nearly_folded;  // l2 = l1 + e + 1e-4: valid (io accepts l2 > l1 + e), nearly locking
    nearly_folded.name = "nearly folded";
    nearly_folded.slider_crank().coupler_length = 0.2505;
    nearly_folded.slider_crank().slider_line_point = {0.0, 0.0004};
    for (const Mechanism& m : {Mechanism{}, short_coupler, nearly_folded, equibal::test::offset_mechanism()}) {
        for (int states = 3; states <= 80; ++states) {
            INFO(m.name << ", " << states << " states");
            const KinematicSweep k = equibal::sweep(m, states);
            const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, states);
            for (int j = 0; j < k.size(); ++j) {
                INFO("state " << j << " at " << k.crank_angle[j] * 180.0 / std::numbers::pi << " deg");
                const auto pose = equibal::test::closed_form_pose(m, k.crank_angle[j]);
                CHECK_THAT(L::C(k.q[j]), AllClose(pose.C, 1e-10));
            }
        }
    }
}

TEST_CASE("dq and ddq match finite differences: of a fine sweep, and of the closed-form positions", "[kinematics]") {
    SECTION("central differences over a sweep in 0.01 deg steps") {
        for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
            INFO(m.name);
            // 0.01 deg steps: the central differences' error h^2/6 q''' is near 1e-9 of the curves.
            const KinematicSweep k = equibal::sweep(m, 36001);
            const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 36001);
            const double w = m.omega();
            REQUIRE(k.omega == Approx(m.speed_rpm * kTwoPi / 60.0).epsilon(1e-15));
            const double v_scale = curve_scale(k.dq), a_scale = curve_scale(k.ddq);
            REQUIRE(v_scale > 1.0);
            for (int j = 1; j + 1 < k.size(); ++j) {
                const double dphi = k.crank_angle[j + 1] - k.crank_angle[j - 1];
                const L::Coordinates v_fd = (k.q[j + 1] - k.q[j - 1]) / dphi * w;
                const L::Coordinates a_fd = (k.dq[j + 1] - k.dq[j - 1]) / dphi * w;
                if (j % 7 != 0) continue;  // a few thousand states is plenty to look at
                CHECK_THAT(L::Coordinates(k.dq[j]), AllClose(v_fd, 1e-6 * v_scale));
                CHECK_THAT(L::Coordinates(k.ddq[j]), AllClose(a_fd, 1e-6 * a_scale));
            }
            // The crank turns at omega and does not accelerate.
            for (int j = 0; j < k.size(); j += 100) {
                CHECK(k.dq[j](4) == w);
                CHECK(k.ddq[j](4) == 0.0);
            }
        }
    }
    SECTION("central differences of the closed form at each state of a coarse sweep") {
        for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
            INFO(m.name);
            const KinematicSweep k = equibal::sweep(m, 97);
            const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 97);
            const double w = m.omega();
            const double v_scale = curve_scale(k.dq), a_scale = curve_scale(k.ddq);
            auto position = [&](double phi) {
                const auto p = equibal::test::closed_form_pose(m, phi);
                Eigen::Vector4d x;
                x << p.B, p.C;
                return x;
            };
            for (int j = 0; j < k.size(); ++j) {
                const double phi = k.crank_angle[j];
                const double h1 = 1e-5, h2 = 1e-3;
                const Eigen::Vector4d v_fd = (position(phi + h1) - position(phi - h1)) / (2 * h1) * w;
                const Eigen::Vector4d a_fd =
                    (position(phi + h2) - 2.0 * position(phi) + position(phi - h2)) / (h2 * h2) * w * w;
                CHECK_THAT(Eigen::Vector4d(k.dq[j].head<4>()), AllClose(v_fd, 1e-6 * v_scale));
                CHECK_THAT(Eigen::Vector4d(k.ddq[j].head<4>()), AllClose(a_fd, 1e-6 * a_scale));
            }
        }
    }
}

TEST_CASE("the first and the last state (0 and 360 deg) are the same configuration", "[kinematics]") {
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
        INFO(m.name);
        for (int states : {3, 37, 361, 1000}) {
            INFO("states " << states);
            const KinematicSweep k = equibal::sweep(m, states);
            const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, states);
            REQUIRE(k.size() == states);
            CHECK(k.crank_angle.front() == 0.0);
            CHECK(k.crank_angle.back() == Approx(kTwoPi).epsilon(1e-15));
            CHECK_THAT(Eigen::Vector4d(k.q.back().head<4>()), AllClose(Eigen::Vector4d(k.q.front().head<4>()), 1e-12));
            CHECK_THAT(k.dq.back(), AllClose(k.dq.front(), 1e-10 * curve_scale(k.dq)));
            CHECK_THAT(k.ddq.back(), AllClose(k.ddq.front(), 1e-10 * curve_scale(k.ddq)));
        }
    }
}

TEST_CASE("Phi_q and dPhi_q/dt dq match finite differences of Phi", "[kinematics]") {
    std::mt19937 rng(21);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
        const SliderCrankLinkage linkage(m.slider_crank());
        for (int trial = 0; trial < 20; ++trial) {
            // Any q, on the constraints or not: Phi is a polynomial in it.
            L::Coordinates q, dq;
            for (int i = 0; i < 5; ++i) {
                q(i) = uniform(-1.0, 1.0);
                dq(i) = uniform(-50.0, 50.0);
            }
            L::Residual Phi;
            L::Jacobian J;
            linkage.evaluate(q, Phi, J);
            const double h = 1e-6;
            L::Jacobian J_fd;
            for (int i = 0; i < 5; ++i) {
                L::Residual plus, minus;
                L::Jacobian unused;
                L::Coordinates qp = q, qm = q;
                qp(i) += h;
                qm(i) -= h;
                linkage.evaluate(qp, plus, unused);
                linkage.evaluate(qm, minus, unused);
                J_fd.col(i) = (plus - minus) / (2 * h);
            }
            CHECK_THAT(J, AllClose(J_fd, 1e-8));
            // The second form returns the same Jacobian.
            L::Jacobian J2;
            linkage.evaluate(q, J2);
            CHECK_THAT(J2, AllClose(J, 0.0));
            // d/dt (Phi_q(q + t dq)) dq at t = 0.
            L::Jacobian Jp, Jm;
            linkage.evaluate(L::Coordinates(q + h * dq), Jp);
            linkage.evaluate(L::Coordinates(q - h * dq), Jm);
            const L::Residual rate_fd = (Jp - Jm) * dq / (2 * h);
            CHECK_THAT(linkage.jacobian_rate_times_velocity(q, dq), AllClose(rate_fd, 1e-6 * dq.squaredNorm()));
        }
    }
}
