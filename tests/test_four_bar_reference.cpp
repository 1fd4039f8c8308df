// The four-bar reference (four_bar_reference.hpp) checked against what does not come from its own formulas:
// the power balance (work-energy theorem), finite differences of the closed-form positions, the momentum
// theorem for the shaking screw, Berkof and Lowen's force balance and the stationary mass centre it implies,
// and Grashof's rule for which cranks turn.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "four_bar_reference.hpp"

namespace fb = equibal::test::four_bar;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Case {
    std::string name;
    fb::Geometry geometry;
    std::array<fb::Link, 3> links;
    double omega;
};

// Centres of mass off every link axis, so that no term of the dynamics vanishes by symmetry.
std::array<fb::Link, 3> off_axis_links(double m1, double m2, double m3, double l1, double l2, double l3) {
    return {fb::Link{m1, 0.45 * l1, 0.3 * l1, 0.12 * l1}, fb::Link{m2, 0.35 * l2, 0.42 * l2, -0.15 * l2},
            fb::Link{m3, 0.4 * l3, 0.55 * l3, 0.1 * l3}};
}

Case crank_rocker(bool open) {
    const fb::Geometry g{{0.0, 0.0}, {0.3, 0.0}, 0.08, 0.28, 0.2, open};
    return {open ? "crank-rocker, open" : "crank-rocker, crossed", g, off_axis_links(0.8, 1.6, 1.2, g.l1, g.l2, g.l3),
            2.0 * std::numbers::pi * 8.0};
}

// Ground link the shortest (l0 = 0.1 + 0.3 + 0.35 + 0.32: s + l = 0.45 < p + q = 0.62): a double crank.
Case drag_link(bool open) {
    const fb::Geometry g{{0.0, 0.0}, {0.1, 0.0}, 0.3, 0.35, 0.32, open};
    return {open ? "drag link, open" : "drag link, crossed", g, off_axis_links(1.1, 1.5, 1.3, g.l1, g.l2, g.l3),
            2.0 * std::numbers::pi * 3.0};
}

// Neither pivot on an axis nor at the origin: a tilted crank-rocker (l0 = 0.2555, crank shortest).
Case offset_crank_rocker() {
    const fb::Geometry g{{0.05, -0.02}, {0.27, 0.11}, 0.07, 0.3, 0.22, true};
    return {"offset crank-rocker", g, off_axis_links(0.6, 1.4, 0.9, g.l1, g.l2, g.l3), 2.0 * std::numbers::pi * 12.0};
}

std::vector<Case> all_cases() {
    return {crank_rocker(true), crank_rocker(false), drag_link(true), drag_link(false), offset_crank_rocker()};
}

// Characteristic length and force of a case: the longest link, and total mass x length x omega^2.
double longest(const fb::Geometry& g) { return std::max({fb::ground_length(g), g.l1, g.l2, g.l3}); }
double total_mass(const std::array<fb::Link, 3>& links) { return links[0].mass + links[1].mass + links[2].mass; }
double force_scale(const Case& c) { return total_mass(c.links) * longest(c.geometry) * c.omega * c.omega; }

double crank_angle(int k, int n) { return kTwoPi * k / (n - 1); }

// n states over one turn, phi = 0 .. 2 pi (both ends included).
std::vector<fb::State> one_turn(const Case& c, int n = 361) {
    std::vector<fb::State> states;
    for (int k = 0; k < n; ++k) states.push_back(fb::solve(c.geometry, c.links, c.omega, crank_angle(k, n)));
    return states;
}

double angle_of(const Vector2d& v) { return std::atan2(v.y(), v.x()); }
// An angle difference brought into (-pi, pi].
double wrapped(double d) { return std::remainder(d, kTwoPi); }

}  // namespace

TEST_CASE("four-bar reference: mobility of textbook linkages", "[four-bar][reference]") {
    // Lengths as ground, crank, coupler, rocker; D on +x from O.
    auto classify = [](double l0, double l1, double l2, double l3) {
        return fb::crank_mobility(fb::Geometry{{0.0, 0.0}, {l0, 0.0}, l1, l2, l3, true});
    };
    using M = fb::CrankMobility;
    CHECK(classify(7, 2, 6, 9) == M::CrankRotates);      // crank shortest: crank-rocker
    CHECK(classify(2, 7, 9, 6) == M::CrankRotates);      // ground shortest: drag link (double crank)
    CHECK(classify(7, 6, 2, 9) == M::CrankCannotTurn);   // coupler shortest: Grashof double-rocker
    CHECK(classify(7, 6, 9, 2) == M::CrankCannotTurn);   // rocker shortest: rocker-crank, the crank only rocks
    CHECK(classify(5, 6, 7, 12) == M::NonGrashof);       // s + l = 17 > p + q = 13: triple rocker
    CHECK(classify(0.3, 0.1, 0.3, 0.1) == M::ChangePoint);  // parallelogram: folds flat at phi = 0 and pi
    CHECK(classify(0.3, 0.1, 0.1, 0.3) == M::ChangePoint);  // kite (deltoid)
    CHECK(classify(0.3, 0.08, 0.28, 0.2) == M::CrankRotates);
    CHECK(classify(0.1, 0.3, 0.35, 0.32) == M::CrankRotates);
    CHECK(fb::crank_mobility(offset_crank_rocker().geometry) == M::CrankRotates);
}

TEST_CASE("four-bar reference: mobility agrees with Grashof's rule and with assembling a whole turn",
          "[four-bar][reference]") {
    std::mt19937 rng(1969);
    std::uniform_real_distribution<double> length(0.05, 1.0);
    int rotating = 0, rocking = 0, non_grashof = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const double l0 = length(rng);
        const fb::Geometry g{{0.1, 0.2}, Vector2d(0.1, 0.2) + l0 * Vector2d(std::cos(0.7), std::sin(0.7)), length(rng),
                             length(rng), length(rng), trial % 2 == 0};
        std::array<double, 4> sorted{l0, g.l1, g.l2, g.l3};
        std::sort(sorted.begin(), sorted.end());
        const double grashof = sorted[0] + sorted[3] - sorted[1] - sorted[2];
        if (std::abs(grashof) < 1e-3) continue;  // too near a change point for a sampled turn to decide
        // Grashof: the crank turns iff s + l < p + q and the crank or the ground is the shortest link.
        const bool grashof_says_rotates = grashof < 0 && std::min(l0, g.l1) == sorted[0];
        // The circle intersection closes at every sampled angle of a turn, or it does not.
        bool assembles_everywhere = true;
        for (int k = 0; k < 720 && assembles_everywhere; ++k) {
            try {
                fb::pose(g, crank_angle(k, 721));
            } catch (const std::domain_error&) {
                assembles_everywhere = false;
            }
        }
        const fb::CrankMobility mobility = fb::crank_mobility(g);
        INFO("trial " << trial << ": l0 " << l0 << ", l1 " << g.l1 << ", l2 " << g.l2 << ", l3 " << g.l3);
        CHECK((mobility == fb::CrankMobility::CrankRotates) == grashof_says_rotates);
        CHECK((mobility == fb::CrankMobility::CrankRotates) == assembles_everywhere);
        CHECK((mobility == fb::CrankMobility::NonGrashof) == (grashof > 0));
        rotating += mobility == fb::CrankMobility::CrankRotates;
        rocking += mobility == fb::CrankMobility::CrankCannotTurn;
        non_grashof += mobility == fb::CrankMobility::NonGrashof;
    }
    // Each class was met often enough for the comparison to mean something.
    CHECK(rotating > 20);
    CHECK(rocking > 20);
    CHECK(non_grashof > 20);
}

TEST_CASE("four-bar reference: positions close the loop on the asked assembly branch", "[four-bar][reference]") {
    for (const Case& c : all_cases()) {
        INFO(c.name);
        REQUIRE(fb::crank_mobility(c.geometry) == fb::CrankMobility::CrankRotates);
        const fb::Geometry& g = c.geometry;
        double worst = 0.0;
        for (const fb::State& st : one_turn(c)) {
            worst = std::max({worst, std::abs((st.C - st.B).norm() - g.l2), std::abs((st.C - g.D).norm() - g.l3),
                              std::abs((st.B - g.O).norm() - g.l1)});
            const double side = fb::cross(g.D - st.B, st.C - st.B);
            CHECK((g.open ? side > 0.0 : side < 0.0));
        }
        INFO("largest length error " << worst << " m");
        CHECK(worst <= 1e-14);
    }
}

TEST_CASE("four-bar reference: a drag link turns all three links fully, a crank-rocker only the crank",
          "[four-bar][reference]") {
    // Sum of the angle increments over a turn: 2 pi for a link that turns with the crank, 0 for one that rocks.
    auto turned = [](const std::vector<fb::State>& states, double fb::State::*angle) {
        double total = 0.0;
        for (std::size_t k = 1; k < states.size(); ++k) total += wrapped(states[k].*angle - states[k - 1].*angle);
        return total;
    };
    for (bool open : {true, false}) {
        const auto drag = one_turn(drag_link(open));
        CHECK(turned(drag, &fb::State::theta2) == Approx(kTwoPi).margin(1e-9));
        CHECK(turned(drag, &fb::State::theta3) == Approx(kTwoPi).margin(1e-9));
        const auto rocker = one_turn(crank_rocker(open));
        CHECK(turned(rocker, &fb::State::theta2) == Approx(0.0).margin(1e-9));
        CHECK(turned(rocker, &fb::State::theta3) == Approx(0.0).margin(1e-9));
    }
}

TEST_CASE("four-bar reference: motor power equals the rate of kinetic energy", "[four-bar][reference]") {
    // Ideal pins and fixed ground pivots do no work, so the motor's power is all the links' dT/dt.
    for (const Case& c : all_cases()) {
        const auto states = one_turn(c);
        double peak_power = 0.0, worst = 0.0;
        for (const fb::State& st : states) peak_power = std::max(peak_power, std::abs(st.motor_torque * c.omega));
        for (const fb::State& st : states)
            worst = std::max(worst, std::abs(st.motor_torque * c.omega - st.kinetic_energy_rate));
        INFO(c.name << ": peak |motor power| " << peak_power << " W, largest |tau omega - dT/dt| " << worst << " W");
        CHECK(peak_power > 0.0);
        CHECK(worst <= 1e-9 * peak_power);
    }
}

TEST_CASE("four-bar reference: the rate of kinetic energy is the derivative of the kinetic energy",
          "[four-bar][reference]") {
    // dT/dt = omega dT/dphi by central differences of T, itself from the closed-form velocities (h = 1e-5:
    // ~1e-10 relative).
    const double h = 1e-5;
    for (const Case& c : all_cases()) {
        double peak = 0.0, worst = 0.0;
        for (int k = 0; k < 72; ++k) {
            const double phi = crank_angle(k, 73);
            const double rate = fb::solve(c.geometry, c.links, c.omega, phi).kinetic_energy_rate;
            const double ahead = fb::solve(c.geometry, c.links, c.omega, phi + h).kinetic_energy;
            const double behind = fb::solve(c.geometry, c.links, c.omega, phi - h).kinetic_energy;
            peak = std::max(peak, std::abs(rate));
            worst = std::max(worst, std::abs(rate - c.omega * (ahead - behind) / (2 * h)));
        }
        INFO(c.name << ": peak |dT/dt| " << peak << " W, largest difference " << worst << " W");
        CHECK(worst <= 1e-8 * peak);
    }
}

TEST_CASE("four-bar reference: velocities and accelerations against finite differences of the positions",
          "[four-bar][reference]") {
    // Central differences in phi, d/dt = omega d/dphi. First differences with h = 1e-5 (truncation ~ h^2,
    // rounding ~ eps / h: ~1e-10 relative); second differences with h = 1e-4 (truncation ~ h^2, rounding
    // ~ eps / h^2: ~1e-8 relative).
    const double h1 = 1e-5, h2 = 1e-4;
    for (const Case& c : all_cases()) {
        const fb::Geometry& g = c.geometry;
        const double L = longest(g), w = c.omega;
        double worst_v = 0.0, worst_w = 0.0, worst_a = 0.0, worst_al = 0.0;
        for (int k = 0; k < 72; ++k) {
            const double phi = crank_angle(k, 73);
            const fb::State st = fb::solve(g, c.links, c.omega, phi);
            const fb::Pose p = fb::pose(g, phi);
            const fb::Pose ahead = fb::pose(g, phi + h1), behind = fb::pose(g, phi - h1);
            const fb::Pose ahead2 = fb::pose(g, phi + h2), behind2 = fb::pose(g, phi - h2);
            auto rate = [&](const Vector2d& plus, const Vector2d& minus) -> Vector2d { return w * (plus - minus) / (2 * h1); };
            auto second = [&](const Vector2d& plus, const Vector2d& mid, const Vector2d& minus) -> Vector2d {
                return w * w * (plus - 2 * mid + minus) / (h2 * h2);
            };
            auto angle_rate = [&](const Vector2d& plus, const Vector2d& minus) {
                return w * wrapped(angle_of(plus) - angle_of(minus)) / (2 * h1);
            };
            auto angle_second = [&](const Vector2d& plus, const Vector2d& mid, const Vector2d& minus) {
                return w * w * (wrapped(angle_of(plus) - angle_of(mid)) - wrapped(angle_of(mid) - angle_of(minus))) / (h2 * h2);
            };
            worst_v = std::max({worst_v, (st.vB - rate(ahead.B, behind.B)).norm(), (st.vC - rate(ahead.C, behind.C)).norm()});
            worst_a = std::max({worst_a, (st.aB - second(ahead2.B, p.B, behind2.B)).norm(),
                                (st.aC - second(ahead2.C, p.C, behind2.C)).norm()});
            worst_w = std::max({worst_w, std::abs(st.w2 - angle_rate(ahead.C - ahead.B, behind.C - behind.B)),
                                std::abs(st.w3 - angle_rate(ahead.C - g.D, behind.C - g.D))});
            worst_al = std::max({worst_al, std::abs(st.al2 - angle_second(ahead2.C - ahead2.B, p.C - p.B, behind2.C - behind2.B)),
                                 std::abs(st.al3 - angle_second(ahead2.C - g.D, p.C - g.D, behind2.C - g.D))});
            // The centres of mass, through the solver's own positions of G.
            const fb::State st_ahead = fb::solve(g, c.links, c.omega, phi + h1), st_behind = fb::solve(g, c.links, c.omega, phi - h1);
            const fb::State st_ahead2 = fb::solve(g, c.links, c.omega, phi + h2), st_behind2 = fb::solve(g, c.links, c.omega, phi - h2);
            for (int i = 0; i < 3; ++i) {
                worst_v = std::max(worst_v, (st.vG[i] - rate(st_ahead.G[i], st_behind.G[i])).norm());
                worst_a = std::max(worst_a, (st.aG[i] - second(st_ahead2.G[i], st.G[i], st_behind2.G[i])).norm());
            }
        }
        INFO(c.name << ": largest errors, relative to omega L, omega, omega^2 L, omega^2: v " << worst_v / (w * L)
                    << ", w " << worst_w / w << ", a " << worst_a / (w * w * L) << ", alpha " << worst_al / (w * w));
        CHECK(worst_v <= 1e-8 * w * L);
        CHECK(worst_w <= 1e-8 * w);
        CHECK(worst_a <= 1e-6 * w * w * L);
        CHECK(worst_al <= 1e-6 * w * w);
    }
}

TEST_CASE("four-bar reference: the shaking screw from the ground reactions is the sum of the inertial wrenches",
          "[four-bar][reference]") {
    // Momentum theorem for the moving links as one system: the external loads on them (fO at O, fD at D, the
    // motor couple) equal the rate of their momentum and angular momentum about the fixed origin,
    // sum [m G x aG + I alpha; m aG]. The base carries the opposite.
    for (const Case& c : all_cases()) {
        const double F = force_scale(c), L = longest(c.geometry);
        double worst_force = 0.0, worst_moment = 0.0, peak_moment = 0.0;
        for (int k = 0; k < 361; ++k) {
            const double phi = crank_angle(k, 361);
            const fb::State st = fb::solve(c.geometry, c.links, c.omega, phi);
            const std::array<double, 3> alpha{0.0, st.al2, st.al3};
            Vector3d inertial = Vector3d::Zero();
            for (int i = 0; i < 3; ++i) {
                const fb::Link& link = c.links[i];
                const Vector2d momentum_rate = link.mass * st.aG[i];
                inertial(0) -= fb::cross(st.G[i], momentum_rate) + link.mass * link.r * link.r * alpha[i];
                inertial.tail<2>() -= momentum_rate;
            }
            worst_force = std::max(worst_force, (st.shaking.tail<2>() - inertial.tail<2>()).norm());
            worst_moment = std::max(worst_moment, std::abs(st.shaking(0) - inertial(0)));
            peak_moment = std::max(peak_moment, std::abs(st.shaking(0)));
        }
        INFO(c.name << ": largest differences relative to M L omega^2 and M L^2 omega^2: force " << worst_force / F
                    << ", moment " << worst_moment / (F * L));
        CHECK(peak_moment > 1e-3 * F * L);
        CHECK(worst_force <= 1e-12 * F);
        CHECK(worst_moment <= 1e-12 * F * L);
    }
}

namespace {

// A Berkof-Lowen design for a case: its masses, a coupler centre off the axis, its radii.
std::array<fb::Link, 3> balanced_links(const Case& c) {
    const auto& l = c.links;
    return fb::berkof_lowen_design(c.geometry, {l[0].mass, l[1].mass, l[2].mass},
                                   Vector2d(0.4 * c.geometry.l2, 0.05 * c.geometry.l2), {l[0].r, l[1].r, l[2].r});
}

double peak_shaking_force(const Case& c) {
    double peak = 0.0;
    for (const fb::State& st : one_turn(c)) peak = std::max(peak, st.shaking.tail<2>().norm());
    return peak;
}

}  // namespace

TEST_CASE("four-bar reference: Berkof-Lowen balance cancels the shaking force, not the moment",
          "[four-bar][reference]") {
    for (Case c : all_cases()) {
        const std::array<fb::Link, 3> unbalanced = c.links;
        c.links = balanced_links(c);
        INFO(c.name);
        const double F = force_scale(c), L = longest(c.geometry);
        REQUIRE(fb::satisfies_berkof_lowen(c.geometry, c.links));
        REQUIRE_FALSE(fb::satisfies_berkof_lowen(c.geometry, unbalanced));
        const fb::BerkofLowenResiduals res = fb::berkof_lowen_residuals(c.geometry, c.links);
        CHECK(res.crank.norm() <= 1e-15 * total_mass(c.links) * L);
        CHECK(res.rocker.norm() <= 1e-15 * total_mass(c.links) * L);

        double peak_force = 0.0, peak_moment = 0.0;
        for (const fb::State& st : one_turn(c)) {
            peak_force = std::max(peak_force, st.shaking.tail<2>().norm());
            peak_moment = std::max(peak_moment, std::abs(st.shaking(0)));
        }
        INFO("peak |shaking force| / (M L omega^2) " << peak_force / F << ", peak |shaking moment| / (M L^2 omega^2) "
                                                     << peak_moment / (F * L));
        CHECK(peak_force <= 1e-9 * F);
        CHECK(peak_moment > 1e-3 * F * L);

        // Without balance, or with the rocker's centre 1 % off, the force is back: the check can fail.
        Case unbalanced_case = c;
        unbalanced_case.links = unbalanced;
        CHECK(peak_shaking_force(unbalanced_case) > 1e-2 * F);
        Case detuned = c;
        detuned.links[2].xC *= 1.01;
        CHECK_FALSE(fb::satisfies_berkof_lowen(detuned.geometry, detuned.links));
        CHECK(peak_shaking_force(detuned) > 1e-5 * F);
    }
}

TEST_CASE("four-bar reference: the Berkof-Lowen design keeps the total centre of mass still", "[four-bar][reference]") {
    // From positions only, none of the accelerations or loads: M G(phi) = sum m_i G_i(phi) is the constant
    // (m1 + m2) O + m3 D + m2 (p2 / l2) (D - O) (four_bar_reference.hpp), and sum m_i vG_i = 0.
    for (Case c : all_cases()) {
        c.links = balanced_links(c);
        const fb::Geometry& g = c.geometry;
        const double M = total_mass(c.links), L = longest(g);
        const std::complex<double> p2 = fb::centre_of(c.links[1]);
        const std::complex<double> O(g.O.x(), g.O.y()), D(g.D.x(), g.D.y());
        const std::complex<double> expected =
            ((c.links[0].mass + c.links[1].mass) * O + c.links[2].mass * D + c.links[1].mass * (p2 / g.l2) * (D - O)) / M;
        double worst_position = 0.0, worst_momentum = 0.0;
        for (const fb::State& st : one_turn(c)) {
            Vector2d centre = Vector2d::Zero(), momentum = Vector2d::Zero();
            for (int i = 0; i < 3; ++i) {
                centre += c.links[i].mass * st.G[i] / M;
                momentum += c.links[i].mass * st.vG[i];
            }
            worst_position = std::max(worst_position, (centre - Vector2d(expected.real(), expected.imag())).norm());
            worst_momentum = std::max(worst_momentum, momentum.norm());
        }
        INFO(c.name << ": largest |G - G0| / L " << worst_position / L << ", largest |momentum| / (M L omega) "
                    << worst_momentum / (M * L * c.omega));
        CHECK(worst_position <= 1e-14 * L);
        CHECK(worst_momentum <= 1e-13 * M * L * c.omega);
    }
    // The unbalanced crank-rocker's centre does move: the check can tell.
    const Case u = crank_rocker(true);
    const auto states = one_turn(u);
    auto centre_of_mass = [&](const fb::State& st) {
        Vector2d centre = Vector2d::Zero();
        for (int i = 0; i < 3; ++i) centre += u.links[i].mass * st.G[i] / total_mass(u.links);
        return centre;
    };
    double travel = 0.0;
    for (const fb::State& st : states) travel = std::max(travel, (centre_of_mass(st) - centre_of_mass(states[0])).norm());
    CHECK(travel > 1e-3 * longest(u.geometry));
}

TEST_CASE("four-bar reference: the linkage refuses crank angles where it cannot close", "[four-bar][reference]") {
    // Rocker-crank (rocker shortest): |D - B| must stay in [l2 - l3, l2 + l3] = [7, 11]; at phi = pi it is
    // l0 + l1 = 13, at phi = pi / 2 sqrt(85) = 9.2.
    const fb::Geometry g{{0.0, 0.0}, {7.0, 0.0}, 6.0, 9.0, 2.0, true};
    const std::array<fb::Link, 3> links{fb::Link{1, 1, 1, 0}, fb::Link{1, 1, 1, 0}, fb::Link{1, 1, 1, 0}};
    CHECK_THROWS_AS(fb::solve(g, links, 1.0, std::numbers::pi), std::domain_error);
    CHECK_NOTHROW(fb::solve(g, links, 1.0, std::numbers::pi / 2));
}
