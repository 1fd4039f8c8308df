// Inverse dynamics with Davies' method (docs/method.md): the shaking screw and the motor torque against Newton-Euler
// on whole links, the equilibrium of every cut, the two network solvers against each other, the regressor
// against the direct path, and a closed-form case with no shaking moment.
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "core/davies.hpp"
#include "core/dynamics.hpp"
#include "newton_euler.hpp"
#include "support.hpp"

using equibal::DesignVector;
using equibal::JointActions;
using equibal::KinematicSweep;
using equibal::Loads;
using equibal::Mechanism;
using equibal::Screw;
using equibal::Vector2d;
using equibal::test::AllClose;
using equibal::test::NewtonEuler;

namespace {

// Unknowns in psi (dynamics.hpp): O (fx, fy), B (fx, fy), C (fx, fy), P (normal force, couple), M.
enum Unknown { kOx = 0, kOy, kBx, kBy, kCx, kCy, kPn, kPc, kM };

// The heaviest test mechanism: the offset one with a 2 kg slider.
Mechanism heavy_offset_mechanism() {
    Mechanism m = equibal::test::offset_mechanism();
    m.name = "heavy offset";
    m.slider_crank().slider_mass = 2.0;
    return m;
}

struct Scale {
    double torque = 0.0, force = 0.0;
};
Scale scale_of(const std::vector<Screw>& curve) {
    Scale s;
    for (const Screw& v : curve) {
        s.torque = std::max(s.torque, std::abs(v(0)));
        s.force = std::max(s.force, v.tail<2>().norm());
    }
    return s;
}

void check_screw(const Screw& actual, const Screw& expected, const Scale& scale, double rtol) {
    CHECK(std::abs(actual(0) - expected(0)) <= rtol * scale.torque);
    CHECK(std::abs(actual(1) - expected(1)) <= rtol * scale.force);
    CHECK(std::abs(actual(2) - expected(2)) <= rtol * scale.force);
}

// Davies' shaking screw against Newton-Euler at every state, for a few random designs.
void check_shaking_against_newton_euler(const Mechanism& m, unsigned seed) {
    const KinematicSweep k = equibal::sweep(m, 181);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 181);
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 6; ++trial) {
        const DesignVector z = equibal::test::random_design(rng);
        std::vector<Screw> reference;
        for (int j = 0; j < k.size(); ++j) reference.push_back(equibal::test::newton_euler(m, k, j, z).shaking);
        const Scale scale = scale_of(reference);
        REQUIRE(scale.torque > 1.0);
        REQUIRE(scale.force > 10.0);
        for (int j = 0; j < k.size(); ++j) {
            INFO("state " << j);
            const Loads loads = equibal::loads_direct(k_linkage.model, k_linkage.data, j, z);
            check_screw(loads.shaking, reference[j], scale, 1e-9);
        }
    }
}

// The action of each coupling (of its `from` body on its `to` body), built here from psi and the unit screws
// of docs/method.md: revolutes at O, B, C; the slide's normal force n = S u through C and its couple; the motor.
struct Actions {
    Screw O, B, C, P, M;
};
Actions actions_of(const JointActions& psi, const Mechanism& m, const Vector2d& B, const Vector2d& C) {
    const Vector2d n = equibal::rotate90(m.slider_crank().slider_line_direction.normalized());
    Actions a;
    a.O = equibal::force_screw(m.slider_crank().crank_pivot, Vector2d(psi(kOx), psi(kOy)));
    a.B = equibal::force_screw(B, Vector2d(psi(kBx), psi(kBy)));
    a.C = equibal::force_screw(C, Vector2d(psi(kCx), psi(kCy)));
    a.P = equibal::force_screw(C, psi(kPn) * n) + equibal::couple_screw(psi(kPc));
    a.M = equibal::couple_screw(psi(kM));
    return a;
}

}  // namespace

TEST_CASE("Davies' shaking screw equals Newton-Euler on whole links", "[dynamics]") {
    SECTION("the paper's linkage") {
        check_shaking_against_newton_euler(Mechanism{}, 31);
    }
    SECTION("slider mass, offset tilted line, O off the origin") {
        check_shaking_against_newton_euler(equibal::test::offset_mechanism(), 32);
        check_shaking_against_newton_euler(heavy_offset_mechanism(), 33);
    }
}

TEST_CASE("the motor torque balances the rate of change of kinetic energy", "[dynamics]") {
    for (const Mechanism& m : {Mechanism{}, heavy_offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 181);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 181);
        std::mt19937 rng(34);
        for (int trial = 0; trial < 5; ++trial) {
            const DesignVector z = equibal::test::random_design(rng);
            std::vector<double> reference, davies;
            for (int j = 0; j < k.size(); ++j) {
                reference.push_back(equibal::test::newton_euler(m, k, j, z).motor_torque);
                const Loads loads = equibal::loads_direct(k_linkage.model, k_linkage.data, j, z);
                davies.push_back(loads.motor_torque);
                CHECK(loads.motor_torque == loads.joint_actions(k_linkage.model.motor_unknown));
            }
            const double peak = equibal::test::peak_of(reference);
            REQUIRE(peak > 1.0);
            for (int j = 0; j < k.size(); ++j) CHECK(std::abs(davies[j] - reference[j]) <= 1e-9 * peak);
        }
    }
}

TEST_CASE("every cut is in equilibrium: coupling actions with cut-set signs plus the inertial screw vanish",
          "[dynamics]") {
    for (const Mechanism& m : {Mechanism{}, heavy_offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 91);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 91);
        std::mt19937 rng(35);
        for (int trial = 0; trial < 4; ++trial) {
            const DesignVector z = equibal::test::random_design(rng);
            for (int j = 0; j < k.size(); ++j) {
                INFO("state " << j);
                const NewtonEuler ne = equibal::test::newton_euler(m, k, j, z);
                const Loads loads = equibal::loads_direct(k_linkage.model, k_linkage.data, j, z);
                const Actions a = actions_of(loads.joint_actions, m, equibal::SliderCrankLinkage::B(k.q[j]),
                                             equibal::SliderCrankLinkage::C(k.q[j]));
                // Size of the terms that must cancel.
                const double f = ne.inertial[0].tail<2>().norm() + ne.inertial[1].tail<2>().norm() +
                                 ne.inertial[2].tail<2>().norm() + 1.0;
                const Scale scale{f * (1.0 + m.slider_crank().crank_pivot.norm() + m.slider_crank().crank_length + m.slider_crank().coupler_length), f};
                // crank: O and M enter it, B leaves it; coupler: B enters, C leaves; slider: C and P enter.
                check_screw(a.O + a.M - a.B + ne.inertial[0], Screw::Zero(), scale, 1e-10);
                check_screw(a.B - a.C + ne.inertial[1], Screw::Zero(), scale, 1e-10);
                check_screw(a.C + a.P + ne.inertial[2], Screw::Zero(), scale, 1e-10);
                // The base carries the opposite of what it puts on the mechanism (Eq. 5).
                check_screw(loads.shaking, Screw(-(a.O + a.P + a.M)), scale, 1e-12);
                // Every force on the point-mass slider acts through C: the slide transmits no couple.
                CHECK(std::abs(loads.joint_actions(kPc)) <= 1e-10 * scale.torque);
            }
        }
    }
}

TEST_CASE("the fixed-direction Schur solver and the plain LU solve give the same joint actions", "[dynamics]") {
    const equibal::LinkageModel paper_model = equibal::linkage_model(Mechanism{});
    const auto& network = paper_model.network;
    for (const Mechanism& m : {Mechanism{}, heavy_offset_mechanism()}) {
        INFO(m.name);
        const std::array<Vector2d, 1> directions = {m.slider_crank().slide_unit()};
        const equibal::FixedDirectionSolver<3> solver(network, directions);
        const KinematicSweep k = equibal::sweep(m, 73);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 73);
        std::mt19937 rng(36);
        std::uniform_real_distribution<double> load(-100.0, 100.0);
        for (int j = 0; j < k.size(); ++j) {
            INFO("state " << j);
            const equibal::NetworkPose pose = equibal::network_pose(k_linkage.model, k_linkage.data, j);
            Eigen::Matrix<double, 9, 4> external;
            for (int i = 0; i < external.size(); ++i) external.data()[i] = load(rng);
            const Eigen::MatrixXd lu = equibal::solve_network(network, pose, external);
            const Eigen::Matrix<double, 4, 9> cases = external.transpose();
            const Eigen::MatrixXd schur = solver.solve(pose.points, cases).transpose();
            REQUIRE(lu.rows() == 9);
            REQUIRE(lu.cols() == 4);
            CHECK_THAT(schur, AllClose(lu, 1e-10 * lu.cwiseAbs().maxCoeff(), 1e-10));
            // The load on the ground from the same psi.
            const Eigen::MatrixXd load_plain = network.ground_load_map(pose) * lu;
            const Eigen::Matrix<double, 4, 9> psi = lu.transpose();
            const Eigen::MatrixXd load_fixed = solver.ground_load(pose.points, psi).transpose();
            CHECK_THAT(load_fixed, AllClose(load_plain, 1e-12 * load_plain.cwiseAbs().maxCoeff()));
        }
    }
}

TEST_CASE("the regressor path ShakingModel::loads agrees with loads_direct at every state", "[dynamics]") {
    for (const Mechanism& m : {Mechanism{}, equibal::test::offset_mechanism(), heavy_offset_mechanism()}) {
        INFO(m.name);
        const KinematicSweep k = equibal::sweep(m, 361);
        const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 361);
        const equibal::ShakingModel model = equibal::shaking_model(k_linkage.model, k_linkage.data);
        REQUIRE(model.size() == k.size());
        for (int j = 0; j < k.size(); ++j) {
            CHECK(model.crank_angle[j] == k.crank_angle[j]);
            CHECK(model.characteristic_length[j] ==
                  Approx((equibal::SliderCrankLinkage::C(k.q[j]) - m.slider_crank().crank_pivot).norm()).epsilon(1e-15));
        }
        std::mt19937 rng(37);
        for (int trial = 0; trial < 5; ++trial) {
            const DesignVector z = equibal::test::random_design(rng);
            std::vector<Loads> direct, regressed;
            for (int j = 0; j < k.size(); ++j) {
                direct.push_back(equibal::loads_direct(k_linkage.model, k_linkage.data, j, z));
                regressed.push_back(model.loads(k_linkage.data, j, equibal::inertial_parameters(k_linkage.model, z)));
            }
            std::vector<Screw> shaking;
            double torque_peak = 0.0, force_peak = 0.0;
            for (const Loads& l : direct) {
                shaking.push_back(l.shaking);
                torque_peak = std::max({torque_peak, std::abs(l.motor_torque), std::abs(l.shaking(0))});
                force_peak = std::max(force_peak, l.joint_actions.head<7>().lpNorm<Eigen::Infinity>());
            }
            const Scale scale = scale_of(shaking);
            JointActions joint_scale(9);
            joint_scale << Eigen::Matrix<double, 7, 1>::Constant(force_peak), torque_peak, torque_peak;
            const DesignVector other = equibal::test::random_design(rng);
            for (int j = 0; j < k.size(); ++j) {
                INFO("state " << j);
                check_screw(regressed[j].shaking, direct[j].shaking, scale, 1e-10);
                // The objective's Y pi + y0, from the cut around all moving bodies, without Davies' solve.
                const equibal::LinkageModel& lm = k_linkage.model;
                check_screw(model.shaking(j, equibal::inertial_parameters(lm, z)), direct[j].shaking, scale, 1e-10);
                // Two designs in one solve give what each gives alone.
                const auto both = model.loads<2>(k_linkage.data, j, {equibal::inertial_parameters(lm, other), equibal::inertial_parameters(lm, z)});
                const JointActions alone = model.loads(k_linkage.data, j, equibal::inertial_parameters(lm, other)).joint_actions;
                CHECK_THAT(both[1].joint_actions, AllClose(regressed[j].joint_actions, 1e-14 * force_peak));
                CHECK_THAT(both[0].joint_actions, AllClose(alone, 1e-14 * force_peak));
                CHECK(std::abs(regressed[j].motor_torque - direct[j].motor_torque) <= 1e-10 * torque_peak);
                for (int i = 0; i < 9; ++i)
                    CHECK(std::abs(regressed[j].joint_actions(i) - direct[j].joint_actions(i)) <= 1e-10 * joint_scale(i));
            }
        }
    }
}

TEST_CASE("a coupler equivalent to masses at B and C leaves no shaking moment about O", "[dynamics]") {
    // In line, O at the origin, constant speed: the crank's masses and a point mass at B move on circles about O
    // at constant speed (centripetal accelerations through O), a point mass at C moves along a line through O.
    // A coupler with yC = 0 and r^2 = xC (l2 - xC) is two point masses at B and C, so no moment about O is left.
    Mechanism m;  // the paper's geometry
    const KinematicSweep k = equibal::sweep(m, 361);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 361);
    const equibal::ShakingModel model = equibal::shaking_model(k_linkage.model, k_linkage.data);
    // The usual size: the initial design's peak shaking moment.
    double usual = 0.0;
    for (int j = 0; j < k.size(); ++j)
        usual = std::max(usual, std::abs(equibal::loads_direct(k_linkage.model, k_linkage.data, j, equibal::DesignSpace{}.initial).shaking(0)));
    REQUIRE(usual > 1.0);
    std::mt19937 rng(38);
    for (double xC2 : {0.02, 0.1, 0.134781419546191, 0.2, 0.33, 0.39}) {
        for (double slider : {0.0, 0.7}) {
            INFO("xC2 " << xC2 << ", slider " << slider);
            m.slider_crank().slider_mass = slider;
            DesignVector z = equibal::test::random_design(rng);  // any crank
            z(3) = std::sqrt(xC2 * (m.slider_crank().coupler_length - xC2));
            z(4) = xC2;
            z(5) = 0.0;
            const equibal::test::Kinematics km = equibal::test::kinematics_of(m, 361);
            const equibal::ShakingModel model_m = equibal::shaking_model(km.model, km.data);
            double force_peak = 0.0;
            for (int j = 0; j < k.size(); ++j) {
                const Loads direct = equibal::loads_direct(km.model, km.data, j, z);
                const Loads regressed = model_m.loads(km.data, j, equibal::inertial_parameters(km.model, z));
                CHECK(std::abs(direct.shaking(0)) <= 1e-9 * usual);
                CHECK(std::abs(regressed.shaking(0)) <= 1e-9 * usual);
                force_peak = std::max(force_peak, direct.shaking.tail<2>().norm());
            }
            CHECK(force_peak > 10.0);  // the shaking force is not balanced: the case is not trivial
        }
        // A coupler radius off the equivalence leaves a moment.
        m.slider_crank().slider_mass = 0.0;
        DesignVector z = equibal::DesignSpace{}.initial;
        z(3) = 1.2 * std::sqrt(xC2 * (m.slider_crank().coupler_length - xC2));
        z(4) = xC2;
        double moment_peak = 0.0;
        for (int j = 0; j < k.size(); ++j)
            moment_peak = std::max(moment_peak, std::abs(model.loads(k_linkage.data, j, equibal::inertial_parameters(k_linkage.model, z)).shaking(0)));
        CHECK(moment_peak > 1e-3 * usual);
    }
}

TEST_CASE("the slider-crank network: couplings, cut-set signs, unit screws and ground map as in docs/method.md",
          "[dynamics]") {
    const equibal::LinkageModel paper_model = equibal::linkage_model(Mechanism{});
    const auto& network = paper_model.network;
    REQUIRE(network.bodies() == 4);
    REQUIRE(network.cuts() == 3);
    REQUIRE(network.unknowns() == 9);
    REQUIRE(network.couplings().size() == 5);
    const char* names[] = {"O", "B", "C", "P", "M"};
    const int first[] = {kOx, kBx, kCx, kPn, kM};
    for (int c = 0; c < 5; ++c) {
        CHECK(network.coupling_index(names[c]) == c);
        CHECK(network.first_unknown(c) == first[c]);
    }
    CHECK(paper_model.motor_unknown == kM);
    CHECK_THROWS_AS(network.coupling_index("Q"), std::logic_error);
    // Rows: crank, coupler, slider. Columns: O (0->1), B (1->2), C (2->3), P (0->3), M (0->1).
    Eigen::Matrix<int, 3, 5> expected;
    expected << 1, -1, 0, 0, 1,
                0, 1, -1, 0, 0,
                0, 0, 1, 1, 0;
    CHECK(network.cut_set() == Eigen::MatrixXi(expected));
    // A coupling between two moving bodies appears in both cuts with opposite signs; one to the ground once.
    for (int c = 0; c < 5; ++c) {
        const auto col = network.cut_set().col(c);
        const auto& coupling = network.couplings()[c];
        CHECK(col.cwiseAbs().sum() == ((coupling.from == 0 || coupling.to == 0) ? 1 : 2));
        if (coupling.from != 0 && coupling.to != 0) CHECK(col.sum() == 0);
    }

    std::mt19937 rng(39);
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const std::array<Vector2d, 3> points = {Vector2d(coordinate(rng), coordinate(rng)),
                                                Vector2d(coordinate(rng), coordinate(rng)),
                                                Vector2d(coordinate(rng), coordinate(rng))};
        const std::array<Vector2d, 1> directions = {Vector2d(coordinate(rng), coordinate(rng))};
        const equibal::NetworkPose pose{points, directions};
        const Vector2d n = equibal::rotate90(directions[0].normalized());
        auto revolute = [](const Vector2d& p) {
            Eigen::Matrix<double, 3, 2> s;
            s << -p.y(), p.x(), 1.0, 0.0, 0.0, 1.0;  // [p x e_x, p x e_y; e_x, e_y]
            return s;
        };
        Eigen::Matrix<double, 3, 2> prismatic;
        prismatic << points[2].x() * n.y() - points[2].y() * n.x(), 1.0, n.x(), 0.0, n.y(), 0.0;
        const Eigen::Vector3d couple(1.0, 0.0, 0.0);
        // Unknown columns in psi order.
        Eigen::Matrix<double, 3, 9> unit;
        unit << revolute(points[0]), revolute(points[1]), revolute(points[2]), prismatic, couple;
        for (int c = 0; c < 5; ++c) {
            const int k0 = network.first_unknown(c), cols = network.couplings()[c].unknowns();
            CHECK_THAT(Eigen::MatrixXd(network.unit_action_screws(c, pose)),
                       AllClose(Eigen::MatrixXd(unit.middleCols(k0, cols)), 1e-15));
        }
        // A = blocks of unit screws times the cut-set signs (crank: O + M - B; coupler: B - C; slider: C + P).
        Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Zero();
        A.block<3, 2>(0, kOx) = unit.middleCols<2>(kOx);
        A.block<3, 1>(0, kM) = unit.col(kM);
        A.block<3, 2>(0, kBx) = -unit.middleCols<2>(kBx);
        A.block<3, 2>(3, kBx) = unit.middleCols<2>(kBx);
        A.block<3, 2>(3, kCx) = -unit.middleCols<2>(kCx);
        A.block<3, 2>(6, kCx) = unit.middleCols<2>(kCx);
        A.block<3, 2>(6, kPn) = unit.middleCols<2>(kPn);
        CHECK_THAT(Eigen::MatrixXd(network.action_matrix(pose)), AllClose(Eigen::MatrixXd(A), 1e-15));
        // The base carries minus the ground's actions on the mechanism: O, P and M.
        Eigen::Matrix<double, 3, 9> G = Eigen::Matrix<double, 3, 9>::Zero();
        G.middleCols<2>(kOx) = -unit.middleCols<2>(kOx);
        G.middleCols<2>(kPn) = -unit.middleCols<2>(kPn);
        G.col(kM) = -unit.col(kM);
        CHECK_THAT(Eigen::MatrixXd(network.ground_load_map(pose)), AllClose(Eigen::MatrixXd(G), 1e-15));
        // coupling_action is the unit screws times that coupling's magnitudes.
        Eigen::VectorXd psi(9);
        for (int i = 0; i < 9; ++i) psi(i) = coordinate(rng);
        CHECK_THAT(network.coupling_action(3, pose, psi), AllClose(Screw(unit.middleCols<2>(kPn) * psi.segment<2>(kPn)), 1e-15));
    }
}

TEST_CASE("the kinematic data hand the loads the sweep's points and natural-coordinate accelerations", "[dynamics]") {
    using L = equibal::SliderCrankLinkage;
    const Mechanism m = heavy_offset_mechanism();
    const KinematicSweep k = equibal::sweep(m, 37);
    const equibal::test::Kinematics k_linkage = equibal::test::kinematics_of(m, 37);
    const equibal::LinkageModel& model = k_linkage.model;
    for (int j = 0; j < k.size(); ++j) {
        const equibal::NetworkPose pose = equibal::network_pose(model, k_linkage.data, j);
        const equibal::LinkMotion crank = equibal::body_motion(model, k_linkage.data, j, 1);
        const equibal::LinkMotion coupler = equibal::body_motion(model, k_linkage.data, j, 2);
        const Vector2d B = L::B(k.q[j]), C = L::C(k.q[j]);
        CHECK_THAT(pose.points[0], AllClose(m.slider_crank().crank_pivot, 0.0));
        CHECK_THAT(pose.points[1], AllClose(B, 0.0));
        CHECK_THAT(pose.points[2], AllClose(C, 0.0));
        CHECK_THAT(pose.directions[0], AllClose(Vector2d(m.slider_crank().slider_line_direction.normalized()), 1e-15));
        CHECK_THAT(crank.origin, AllClose(m.slider_crank().crank_pivot, 0.0));
        CHECK_THAT(crank.axis, AllClose(Vector2d(B - m.slider_crank().crank_pivot), 1e-15));
        CHECK_THAT(crank.origin_acceleration, AllClose(Vector2d(Vector2d::Zero()), 0.0));
        CHECK_THAT(crank.axis_acceleration, AllClose(Vector2d(L::B(k.ddq[j])), 0.0));
        CHECK(crank.length == m.slider_crank().crank_length);
        CHECK_THAT(coupler.origin, AllClose(B, 0.0));
        CHECK_THAT(coupler.axis, AllClose(Vector2d(C - B), 1e-15));
        CHECK_THAT(coupler.origin_acceleration, AllClose(Vector2d(L::B(k.ddq[j])), 0.0));
        CHECK_THAT(coupler.axis_acceleration, AllClose(Vector2d(L::C(k.ddq[j]) - L::B(k.ddq[j])), 1e-12));
        CHECK(coupler.length == m.slider_crank().coupler_length);
        CHECK_THAT(k_linkage.data.acceleration_of(j, 2), AllClose(Vector2d(L::C(k.ddq[j])), 0.0));
        CHECK_THAT(k_linkage.data.velocity[static_cast<std::size_t>(j) * 3 + 2], AllClose(Vector2d(L::C(k.dq[j])), 0.0));
    }
}
