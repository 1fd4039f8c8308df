// The dimensionless coefficients (Eq. 6-7) and the objective of Eq. 8: the collapsed quadratic form against the
// sum over the direct path's shaking screws, its gradient against finite differences, and the paper's numbers.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "core/dynamics.hpp"
#include "core/objective.hpp"
#include "newton_euler.hpp"
#include "support.hpp"

using equibal::DesignSpace;
using equibal::DesignVector;
using equibal::KinematicSweep;
using equibal::Mechanism;
using equibal::Screw;
using equibal::Vector2d;
using equibal::test::AllClose;
using L = equibal::SliderCrankLinkage;

namespace {

// Table 2's optimum as printed.
const DesignVector kPaperOptimum = (DesignVector(6) << 0.590216198564465, -0.25, -0.000000000458085,
                                    0.189067535151063, 0.134781419546191, -0.000000000512467).finished();

std::vector<Screw> direct_shaking(const equibal::test::Kinematics& k, const DesignVector& z) {
    std::vector<Screw> s;
    for (int j = 0; j < k.data.size(); ++j) s.push_back(equibal::loads_direct(k.model, k.data, j, z).shaking);
    return s;
}

// Eq. 8 written out: sum over states of (1 - nu) Pi4^2 + nu Pi5^2, Pi4 = |F| / (m x w^2), Pi5 = tau / (m x^2 w^2),
// m the total mass, x = |OC|.
double eq8(const Mechanism& m, const KinematicSweep& k, const std::vector<Screw>& shaking, double nu) {
    const double mass = m.slider_crank().crank_mass + m.slider_crank().coupler_mass + m.slider_crank().slider_mass, w = m.speed_rpm * std::numbers::pi / 30.0;
    double f = 0.0;
    for (int j = 0; j < k.size(); ++j) {
        const double x = (L::C(k.q[j]) - m.slider_crank().crank_pivot).norm();
        const double Pi4 = shaking[j].tail<2>().norm() / (mass * x * w * w);
        const double Pi5 = shaking[j](0) / (mass * x * x * w * w);
        f += (1.0 - nu) * Pi4 * Pi4 + nu * Pi5 * Pi5;
    }
    return f;
}

}  // namespace

TEST_CASE("the collapsed quadratic form equals Eq. 8 summed over the direct path's shaking screws", "[objective]") {
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 121);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 121);
        const equibal::ShakingModel model = equibal::shaking_model(k_linkage.model, k_linkage.data);
        const equibal::Scales scales = equibal::Scales::of(k_linkage.model);
        std::mt19937 rng(41);
        for (double nu : {0.0, 0.3, 1.0}) {
            INFO("nu " << nu);
            const equibal::ObjectiveForm form = equibal::collapse_objective(model, nu, scales);
            for (int trial = 0; trial < 8; ++trial) {
                const DesignVector z = equibal::test::random_design(rng);
                const std::vector<Screw> shaking = direct_shaking(k_linkage, z);
                const double by_hand = eq8(m, k, shaking, nu);
                REQUIRE(by_hand > 0.0);
                CHECK(equibal::objective(form, k_linkage.model, z) == Approx(by_hand).epsilon(1e-10));
                CHECK(form(equibal::inertial_parameters(k_linkage.model, z)) == Approx(by_hand).epsilon(1e-10));
                CHECK(equibal::objective_from_shaking(shaking, model.characteristic_length, nu, scales) ==
                      Approx(by_hand).epsilon(1e-12));
            }
        }
    }
}

TEST_CASE("state weights follow Eq. 6-7, so Eq. 8 is linear in nu: f_nu = (1 - nu) f_0 + nu f_1", "[objective]") {
    const equibal::Scales s{3.2, 41.0};
    for (double nu : {0.0, 0.25, 1.0}) {
        for (double x : {0.15, 0.4, 0.65}) {
            const double F = s.mass * x * s.omega * s.omega, T = s.mass * x * x * s.omega * s.omega;
            const Eigen::Vector3d expected(nu / (T * T), (1 - nu) / (F * F), (1 - nu) / (F * F));
            CHECK_THAT(equibal::state_weights(nu, s, x), AllClose(expected, 0.0, 1e-15));
        }
    }
    const Mechanism m = equibal::test::offset_mechanism();
    CHECK(equibal::Scales::of(equibal::linkage_model(m)).mass == Approx(m.slider_crank().crank_mass + m.slider_crank().coupler_mass + m.slider_crank().slider_mass).epsilon(1e-15));
    CHECK(equibal::Scales::of(equibal::linkage_model(m)).omega == Approx(730.0 * 2.0 * std::numbers::pi / 60.0).epsilon(1e-15));
    // Linear in nu, through the collapsed forms.
    const KinematicSweep k = equibal::sweep(m, 61);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 61);
    const equibal::ShakingModel model = equibal::shaking_model(k_linkage.model, k_linkage.data);
    const equibal::Scales scales = equibal::Scales::of(k_linkage.model);
    const auto f0 = equibal::collapse_objective(model, 0.0, scales), f1 = equibal::collapse_objective(model, 1.0, scales);
    std::mt19937 rng(42);
    for (double nu : {0.1, 0.5, 0.8}) {
        const auto f = equibal::collapse_objective(model, nu, scales);
        for (int trial = 0; trial < 5; ++trial) {
            const DesignVector z = equibal::test::random_design(rng);
            CHECK(equibal::objective(f, k_linkage.model, z) ==
                  Approx((1 - nu) * equibal::objective(f0, k_linkage.model, z) + nu * equibal::objective(f1, k_linkage.model, z)).epsilon(1e-12));
        }
    }
}

TEST_CASE("the objective's gradient and d pi / d z match central finite differences", "[objective]") {
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 121);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 121);
        const equibal::ShakingModel model = equibal::shaking_model(k_linkage.model, k_linkage.data);
        const DesignSpace space;
        std::mt19937 rng(43);
        for (double nu : {0.0, 0.5, 1.0}) {
            const auto form = equibal::collapse_objective(model, nu, equibal::Scales::of(k_linkage.model));
            for (int trial = 0; trial < 10; ++trial) {
                // Interior points: a tenth of the box away from every bound.
                DesignSpace inner = space;
                inner.lower = space.lower + 0.1 * (space.upper - space.lower);
                inner.upper = space.upper - 0.1 * (space.upper - space.lower);
                const DesignVector z = equibal::test::random_design(rng, inner);
                DesignVector gradient;
                const double f = equibal::objective(form, k_linkage.model, z, &gradient);
                CHECK(f == equibal::objective(form, k_linkage.model, z));
                DesignVector fd(6);
                for (int i = 0; i < 6; ++i) {
                    const double h = 1e-5 * (space.upper(i) - space.lower(i));
                    DesignVector zp = z, zm = z;
                    zp(i) += h;
                    zm(i) -= h;
                    fd(i) = (equibal::objective(form, k_linkage.model, zp) - equibal::objective(form, k_linkage.model, zm)) / (2 * h);
                }
                INFO("gradient " << gradient.transpose() << "\nfinite differences " << fd.transpose());
                CHECK_THAT(gradient, AllClose(fd, 1e-6 * fd.lpNorm<Eigen::Infinity>(), 1e-6));
            }
        }
    }
    {  // d pi / d z, and pi itself
        const Mechanism mo = equibal::test::offset_mechanism();
        const equibal::LinkageModel lmo = equibal::linkage_model(mo);
        std::mt19937 rng(44);
        for (int trial = 0; trial < 20; ++trial) {
            const DesignVector z = equibal::test::random_design(rng);
            const Eigen::MatrixXd J = equibal::inertial_parameters_jacobian(lmo, z);
            Eigen::Matrix<double, 6, 6> fd;
            const double h = 1e-6;
            for (int i = 0; i < 6; ++i) {
                DesignVector zp = z, zm = z;
                zp(i) += h;
                zm(i) -= h;
                fd.col(i) = (equibal::inertial_parameters(lmo, zp) - equibal::inertial_parameters(lmo, zm)) / (2 * h);
            }
            CHECK_THAT(J, AllClose(fd, 1e-8));
            // pi = (m1 xC1, m1 yC1, m1 (r1^2 + xC1^2 + yC1^2), the same for the coupler with m2).
            equibal::InertialParameters expected(6);
            expected << mo.slider_crank().crank_mass * z(1), mo.slider_crank().crank_mass * z(2), mo.slider_crank().crank_mass * (z(0) * z(0) + z(1) * z(1) + z(2) * z(2)),
                mo.slider_crank().coupler_mass * z(4), mo.slider_crank().coupler_mass * z(5), mo.slider_crank().coupler_mass * (z(3) * z(3) + z(4) * z(4) + z(5) * z(5));
            CHECK_THAT(equibal::inertial_parameters(lmo, z), AllClose(expected, 0.0, 1e-15));
        }
    }
}

TEST_CASE("dimensionless() computes Pi1..Pi5 by their definitions", "[objective]") {
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 73);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 73);
        const double mass = m.slider_crank().crank_mass + m.slider_crank().coupler_mass + m.slider_crank().slider_mass, w = m.omega();
        const Vector2d u = m.slider_crank().slider_line_direction.normalized();
        std::mt19937 rng(45);
        const DesignVector z = equibal::test::random_design(rng);
        for (int j = 0; j < k.size(); ++j) {
            const Screw shaking = equibal::loads_direct(k_linkage.model, k_linkage.data, j, z).shaking;
            const equibal::DimensionlessState d = equibal::dimensionless(k_linkage.model, k_linkage.data, j, shaking);
            const double x = (L::C(k.q[j]) - m.slider_crank().crank_pivot).norm();
            const equibal::test::NewtonEuler ne = equibal::test::newton_euler(m, k, j, z);
            CHECK(d.Pi1 == Approx(u.dot(L::C(k.dq[j])) / (x * w)).margin(1e-14));
            CHECK(d.Pi2 == Approx(u.dot(L::C(k.ddq[j])) / (x * w * w)).margin(1e-14));
            CHECK(d.Pi3 == Approx(ne.coupler.alpha / (w * w)).margin(1e-13));
            CHECK(d.Pi4 == Approx(std::hypot(shaking(1), shaking(2)) / (mass * x * w * w)).epsilon(1e-14));
            CHECK(d.Pi5 == Approx(shaking(0) / (mass * x * x * w * w)).epsilon(1e-14).margin(1e-300));
        }
    }
}

TEST_CASE("the paper's Pi1..Pi3 follow the closed-form slider and coupler motion", "[objective][paper]") {
    const Mechanism m;
    const double l1 = m.slider_crank().crank_length, l2 = m.slider_crank().coupler_length;
    const KinematicSweep k = equibal::sweep(m, 73);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 73);
    const Screw zero = Screw::Zero();
    // x_C(phi) and the coupler's angle beta(phi), with C - B = l2 (cos beta, sin beta).
    auto xC = [&](double phi) { return l1 * std::cos(phi) + std::sqrt(l2 * l2 - l1 * l1 * std::sin(phi) * std::sin(phi)); };
    auto beta = [&](double phi) { return std::atan2(-l1 * std::sin(phi), xC(phi) - l1 * std::cos(phi)); };
    const double h = 1e-3;
    for (int j = 0; j < k.size(); ++j) {
        const double phi = k.crank_angle[j], x = xC(phi);
        const double s = std::sin(phi), c = std::cos(phi);
        const double dx = -l1 * s - l1 * l1 * s * c / std::sqrt(l2 * l2 - l1 * l1 * s * s);  // dx_C / dphi
        const double ddx = (xC(phi + h) - 2 * x + xC(phi - h)) / (h * h);
        const double ddbeta = (beta(phi + h) - 2 * beta(phi) + beta(phi - h)) / (h * h);
        const equibal::DimensionlessState d = equibal::dimensionless(k_linkage.model, k_linkage.data, j, zero);
        // Pi1 = v / (x w) = x' / x; Pi2 = a / (x w^2) = x'' / x; Pi3 = alpha / w^2 = beta''.
        CHECK(d.Pi1 == Approx(dx / x).margin(1e-12));
        CHECK(d.Pi2 == Approx(ddx / x).margin(1e-6));
        CHECK(d.Pi3 == Approx(ddbeta).margin(1e-6));
        CHECK(d.Pi4 == 0.0);
        CHECK(d.Pi5 == 0.0);
    }
}

TEST_CASE("the paper's objective: 78.031 at z0 and 3.34996 at Table 2's optimum", "[objective][paper]") {
    const equibal::Problem problem;
    const KinematicSweep k = equibal::sweep(problem.mechanism, problem.settings.states);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(problem.mechanism, problem.settings.states);
    REQUIRE(k.size() == 361);
    const equibal::ShakingModel model = equibal::shaking_model(k_linkage.model, k_linkage.data);
    const auto form = equibal::collapse_objective(model, 0.5, equibal::Scales::of(k_linkage.model));
    CHECK(problem.settings.nu == 0.5);
    CHECK(equibal::objective(form, k_linkage.model, problem.design.initial) == Approx(78.031).margin(5e-4));
    CHECK(equibal::objective(form, k_linkage.model, kPaperOptimum) == Approx(3.34996).margin(5e-6));
    // The direct path gives the same numbers.
    CHECK(eq8(problem.mechanism, k, direct_shaking(k_linkage, problem.design.initial), 0.5) ==
          Approx(78.031).margin(5e-4));
    CHECK(eq8(problem.mechanism, k, direct_shaking(k_linkage, kPaperOptimum), 0.5) ==
          Approx(3.34996).margin(5e-6));
}
