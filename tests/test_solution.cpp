// Every value the writers put in results.json and curves.csv, read back from the written text and compared at
// every state, for both designs, with references that share nothing with the solver's dynamics: Newton-Euler
// on whole links body by body (newton_euler.hpp), closed-form positions, and the definitions of Pi1..Pi5. The
// mechanism breaks the paper's symmetries: O off the origin, a tilted slide line offset from O, a slider
// mass and turned triangles. A value written in the wrong place, or a series under the wrong label, fails here.
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/results.hpp"
#include "newton_euler.hpp"
#include "support.hpp"

using equibal::DesignVector;
using equibal::KinematicSweep;
using equibal::Mechanism;
using equibal::Problem;
using equibal::Solution;
using equibal::Vector2d;
using nlohmann::json;

namespace {

constexpr int kStates = 181;

struct Solved {
    Problem problem;
    equibal::PreparedProblem prepared;
    equibal::BalancingResult result;
    Solution solution;
    json results;                             // results.json, parsed back
    std::vector<std::vector<double>> csv;     // curves.csv rows, parsed back
    std::vector<std::string> csv_header;
    KinematicSweep sweep;  // the slider-crank's q, dq, ddq for the Newton-Euler reference
};

Problem offset_problem() {
    Problem p;
    p.mechanism = equibal::test::offset_mechanism();
    p.settings.states = kStates;
    return p;
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
    return fields;
}

const Solved& solved() {
    static const Solved s = [] {
        const Problem problem = offset_problem();
        Solved out{problem, equibal::prepare(problem), {}, {}, {}, {}, {}, equibal::sweep(problem.mechanism, kStates)};
        out.result = equibal::balance(out.prepared, out.problem.settings.nu);
        out.solution = equibal::describe(out.prepared, out.result);
        out.results = json::parse(equibal::io::results_json(out.solution));
        std::istringstream csv(equibal::io::curves_csv(out.solution));
        std::string line;
        std::getline(csv, line);
        out.csv_header = split(line);
        while (std::getline(csv, line)) {
            std::vector<double> row;
            for (const std::string& field : split(line)) row.push_back(std::stod(field));
            out.csv.push_back(row);
        }
        return out;
    }();
    return s;
}

DesignVector design_vector(const std::vector<double>& z) {
    REQUIRE(z.size() == 6);
    return Eigen::Map<const Eigen::VectorXd>(z.data(), 6);
}

// The largest |value| of a reference series: the scale its errors are measured against.
double scale_of(const std::vector<double>& reference) {
    double s = 0.0;
    for (double v : reference) s = std::max(s, std::abs(v));
    return s;
}

// `written` equals `reference` at every state, to rtol of the reference's largest value (or atol when that
// is 0, as for a couple that must vanish).
void check_series(const std::string& label, const std::vector<double>& written, const std::vector<double>& reference,
                  double rtol = 1e-8, double atol = 1e-9) {
    INFO(label);
    REQUIRE(written.size() == reference.size());
    const double tolerance = std::max(rtol * scale_of(reference), atol);
    for (std::size_t j = 0; j < reference.size(); ++j) {
        INFO("state " << j);
        CHECK(std::abs(written[j] - reference[j]) <= tolerance);
    }
}

// Every per-state quantity of one design from the independent references, keyed as results.json names them.
std::map<std::string, std::vector<double>> references(const Mechanism& m, const KinematicSweep& k, const DesignVector& z) {
    std::map<std::string, std::vector<double>> r;
    const double M = m.total_mass(), w = m.omega();
    const Vector2d u = m.slider_crank().slide_unit();
    for (int j = 0; j < k.size(); ++j) {
        const equibal::test::NewtonEuler ne = equibal::test::newton_euler(m, k, j, z);
        const equibal::test::JointLoadsNE loads = equibal::test::joint_loads_newton_euler(m, k, j, z);
        const auto pose = equibal::test::closed_form_pose(m, k.crank_angle[j]);
        const double x = (pose.C - m.slider_crank().crank_pivot).norm();  // the length of Eq. 6-7
        r["torque"].push_back(ne.shaking(0));
        r["force_x"].push_back(ne.shaking(1));
        r["force_y"].push_back(ne.shaking(2));
        r["motor_torque"].push_back(loads.motor_torque);
        r["motor_torque (power balance)"].push_back(ne.motor_torque);
        r["force_coefficient"].push_back(ne.shaking.tail<2>().norm() / (M * x * w * w));  // Eq. 6
        r["torque_coefficient"].push_back(ne.shaking(0) / (M * x * x * w * w));         // Eq. 7
        r["Pi1"].push_back(u.dot(ne.vC) / (x * w));
        r["Pi2"].push_back(u.dot(ne.aC) / (x * w * w));
        r["Pi3"].push_back(ne.coupler.alpha / (w * w));
        r["O.fx"].push_back(loads.O.x());
        r["O.fy"].push_back(loads.O.y());
        r["B.fx"].push_back(loads.B.x());
        r["B.fy"].push_back(loads.B.y());
        r["C.fx"].push_back(loads.C.x());
        r["C.fy"].push_back(loads.C.y());
        r["P.normal_force"].push_back(loads.normal_force);
        r["P.couple"].push_back(loads.guide_couple);
        r["M.torque"].push_back(loads.motor_torque);
        r["B.x"].push_back(pose.B.x());
        r["B.y"].push_back(pose.B.y());
        r["C.x"].push_back(pose.C.x());
        r["C.y"].push_back(pose.C.y());
        const Vector2d centre =
            (m.slider_crank().crank_mass * ne.crank.G + m.slider_crank().coupler_mass * ne.coupler.G + m.slider_crank().slider_mass * ne.C) / M;
        r["centre_of_mass.x"].push_back(centre.x());
        r["centre_of_mass.y"].push_back(centre.y());
    }
    return r;
}

std::vector<double> component(const json& points, int c) {
    std::vector<double> out;
    for (const json& p : points) out.push_back(p[c].get<double>());
    return out;
}

}  // namespace

TEST_CASE("results.json: every per-state series of both designs equals Newton-Euler and the definitions",
          "[solution][results]") {
    const Solved& s = solved();
    const Mechanism& m = s.problem.mechanism;
    const json& curves = s.results["curves"];
    REQUIRE(curves["crank_angle_deg"].size() == kStates);
    for (int j = 0; j < kStates; ++j)
        CHECK(curves["crank_angle_deg"][j].get<double>() == Approx(360.0 * j / (kStates - 1)).margin(1e-12));

    for (const char* design : {"initial", "balanced"}) {
        INFO(design);
        const DesignVector z = design_vector(s.results[design]["z"].get<std::vector<double>>());
        const auto ref = references(m, s.sweep, z);
        const json& c = curves[design];
        for (const char* key : {"torque", "force_x", "force_y", "motor_torque", "force_coefficient", "torque_coefficient"})
            check_series(key, c[key].get<std::vector<double>>(), ref.at(key));
        // The motor torque also balances the rate of change of kinetic energy: a second reference.
        check_series("motor torque by power", c["motor_torque"].get<std::vector<double>>(),
                     ref.at("motor_torque (power balance)"));
        for (const char* joint : {"O", "B", "C"})
            for (const char* comp : {"fx", "fy"}) {
                const std::string key = std::string(joint) + "." + comp;
                check_series(key, c["joints"][joint][comp].get<std::vector<double>>(), ref.at(key));
            }
        check_series("P.normal_force", c["joints"]["P"]["normal_force"].get<std::vector<double>>(), ref.at("P.normal_force"));
        check_series("P.couple", c["joints"]["P"]["couple"].get<std::vector<double>>(), ref.at("P.couple"), 0.0, 1e-9);
        check_series("M.torque", c["joints"]["M"]["torque"].get<std::vector<double>>(), ref.at("M.torque"));
    }
    // Pi1..Pi3 depend on the kinematics only.
    const auto ref = references(m, s.sweep, s.result.z_initial);
    for (const char* key : {"Pi1", "Pi2", "Pi3"})
        check_series(key, curves["dimensionless"][key].get<std::vector<double>>(), ref.at(key));
}

TEST_CASE("results.json: the designs' summaries follow from their own series", "[solution][results]") {
    const Solved& s = solved();
    for (const char* design : {"initial", "balanced"}) {
        INFO(design);
        const json& c = s.results["curves"][design];
        const json& d = s.results[design];
        auto peak = [&](const char* key) { return scale_of(c[key].get<std::vector<double>>()); };
        CHECK(d["peak"]["torque"].get<double>() == peak("torque"));
        CHECK(d["peak"]["force_x"].get<double>() == peak("force_x"));
        CHECK(d["peak"]["force_y"].get<double>() == peak("force_y"));
        // Over all the states of Eq. 8 (the coefficients), or over one turn with each pose once (the curves:
        // the last state is the first pose again).
        auto rms = [&](const char* key, int states = kStates) {
            const std::vector<double> v = c[key].get<std::vector<double>>();
            double sum = 0.0;
            for (int j = 0; j < states; ++j) sum += v[static_cast<std::size_t>(j)] * v[static_cast<std::size_t>(j)];
            return std::sqrt(sum / states);
        };
        for (const char* key : {"torque", "force_x", "force_y"})
            CHECK(d["rms"][key].get<double>() == Approx(rms(key, kStates - 1)).epsilon(1e-12));
        CHECK(d["rms_force_coefficient"].get<double>() == Approx(rms("force_coefficient")).epsilon(1e-12));
        CHECK(d["rms_torque_coefficient"].get<double>() == Approx(rms("torque_coefficient")).epsilon(1e-12));
        // Eq. 8 from the written coefficients.
        const double nu = s.results["nu"].get<double>();
        double f = 0.0;
        for (int j = 0; j < kStates; ++j) {
            const double F = c["force_coefficient"][j].get<double>(), T = c["torque_coefficient"][j].get<double>();
            f += (1.0 - nu) * F * F + nu * T * T;
        }
        CHECK(d["objective"].get<double>() == Approx(f).epsilon(1e-12));
    }
    const double initial = s.results["initial"]["peak"]["force_y"].get<double>();
    const double balanced = s.results["balanced"]["peak"]["force_y"].get<double>();
    CHECK(s.results["reduction_percent"]["force_y"].get<double>() == Approx(100.0 * (1.0 - balanced / initial)));
}

TEST_CASE("curves.csv: each column is the series its header names, against Newton-Euler", "[solution][results]") {
    const Solved& s = solved();
    const Mechanism& m = s.problem.mechanism;
    REQUIRE(s.csv.size() == kStates);
    const std::map<std::string, std::map<std::string, std::vector<double>>> ref = {
        {"initial", references(m, s.sweep, s.result.z_initial)},
        {"balanced", references(m, s.sweep, s.result.z_balanced)}};
    REQUIRE(s.csv_header.front() == "crank_angle_deg");
    for (std::size_t col = 0; col < s.csv_header.size(); ++col) {
        std::vector<double> column;
        for (const auto& row : s.csv) column.push_back(row.at(col));
        const std::string& name = s.csv_header[col];
        if (col == 0) {
            check_series(name, column, s.solution.crank_angle_deg, 0.0, 1e-12);
            continue;
        }
        // "<quantity>_<design>", the quantity named as in results.json.
        const std::size_t cut = name.rfind('_');
        const std::string quantity = name.substr(0, cut), design = name.substr(cut + 1);
        check_series(name, column, ref.at(design).at(quantity));
    }
}

TEST_CASE("results.json geometry: joints on the closed form, the slide, the links", "[solution][geometry]") {
    const Solved& s = solved();
    const Mechanism& m = s.problem.mechanism;
    const json& g = s.results["geometry"];
    const auto ref = references(m, s.sweep, s.result.z_initial);
    for (int j = 0; j < kStates; ++j) {
        CHECK(g["joints"]["O"][j][0].get<double>() == m.slider_crank().crank_pivot.x());
        CHECK(g["joints"]["O"][j][1].get<double>() == m.slider_crank().crank_pivot.y());
    }
    check_series("B.x", component(g["joints"]["B"], 0), ref.at("B.x"), 1e-12);
    check_series("B.y", component(g["joints"]["B"], 1), ref.at("B.y"), 1e-12);
    check_series("C.x", component(g["joints"]["C"], 0), ref.at("C.x"), 1e-12);
    check_series("C.y", component(g["joints"]["C"], 1), ref.at("C.y"), 1e-12);

    const Vector2d u = m.slider_crank().slide_unit();
    CHECK(g["slide"]["point"] == json::array({m.slider_crank().slider_line_point.x(), m.slider_crank().slider_line_point.y()}));
    CHECK(g["slide"]["direction"][0].get<double>() == Approx(u.x()).margin(1e-15));
    CHECK(g["slide"]["direction"][1].get<double>() == Approx(u.y()).margin(1e-15));
    CHECK(g["links"] == json::parse(R"([{"name": "crank", "joints": ["O", "B"]},
                                         {"name": "coupler", "joints": ["B", "C"]},
                                         {"name": "slider", "joints": ["C"]}])"));
}

TEST_CASE("results.json geometry: point masses reproduce each link's mass, centre and m r^2, and the slider sits at C",
          "[solution][geometry]") {
    const Solved& s = solved();
    const Mechanism& m = s.problem.mechanism;
    const KinematicSweep& k = s.sweep;
    for (const char* design : {"initial", "balanced"}) {
        INFO(design);
        const DesignVector z = design_vector(s.results[design]["z"].get<std::vector<double>>());
        const json& masses = s.results["geometry"][design]["point_masses"];
        REQUIRE(masses.size() == 7);  // three per designed link and the slider's
        std::map<std::string, std::vector<const json*>> by_link;
        for (const json& pm : masses) {
            REQUIRE(pm["positions"].size() == kStates);
            by_link[pm["link"].get<std::string>()].push_back(&pm);
        }
        REQUIRE(by_link["crank"].size() == 3);
        REQUIRE(by_link["coupler"].size() == 3);
        REQUIRE(by_link["slider"].size() == 1);
        CHECK((*by_link["slider"][0])["mass"].get<double>() == m.slider_crank().slider_mass);

        const std::map<std::string, std::pair<double, double>> link_mass_radius = {
            {"crank", {m.slider_crank().crank_mass, z(0)}}, {"coupler", {m.slider_crank().coupler_mass, z(3)}}};
        for (int j = 0; j < kStates; j += 9) {
            INFO("state " << j);
            const equibal::test::NewtonEuler ne = equibal::test::newton_euler(m, k, j, z);
            const std::map<std::string, Vector2d> centre = {{"crank", ne.crank.G}, {"coupler", ne.coupler.G}};
            for (const auto& [link, mass_radius] : link_mass_radius) {
                INFO(link);
                const auto [mass, radius] = mass_radius;
                double total = 0.0, second_moment = 0.0;
                Vector2d first = Vector2d::Zero();
                for (const json* pm : by_link[link]) {
                    const double mk = (*pm)["mass"].get<double>();
                    const Vector2d p((*pm)["positions"][j][0].get<double>(), (*pm)["positions"][j][1].get<double>());
                    CHECK(mk == Approx(mass / 3.0).epsilon(1e-15));
                    CHECK((p - centre.at(link)).norm() == Approx(radius).epsilon(1e-9));  // the circumcircle
                    total += mk;
                    first += mk * p;
                    second_moment += mk * (p - centre.at(link)).squaredNorm();
                }
                CHECK(total == Approx(mass).epsilon(1e-15));
                CHECK_THAT((first / total).eval(), equibal::test::AllClose(centre.at(link), 1e-12));
                CHECK(second_moment == Approx(mass * radius * radius).epsilon(1e-9));  // I = m r^2 about G
            }
            const json& slider = (*by_link["slider"][0])["positions"][j];
            CHECK_THAT(Vector2d(slider[0].get<double>(), slider[1].get<double>()),
                       equibal::test::AllClose(ne.C, 1e-12));
        }
    }
}

TEST_CASE("results.json geometry: the centre of mass is the mass-weighted centre, and M times its second difference "
          "is minus the shaking force",
          "[solution][geometry]") {
    const Solved& s = solved();
    const Mechanism& m = s.problem.mechanism;
    const double M = m.total_mass();
    const double dt = (2.0 * std::numbers::pi / (kStates - 1)) / m.omega();
    for (const char* design : {"initial", "balanced"}) {
        INFO(design);
        const DesignVector z = design_vector(s.results[design]["z"].get<std::vector<double>>());
        const auto ref = references(m, s.sweep, z);
        const json& com = s.results["geometry"][design]["centre_of_mass"];
        const std::vector<double> x = component(com, 0), y = component(com, 1);
        check_series("centre_of_mass.x", x, ref.at("centre_of_mass.x"), 1e-12);
        check_series("centre_of_mass.y", y, ref.at("centre_of_mass.y"), 1e-12);

        // Force balance is keeping this point still: -F_sh = M a_G, here by central differences, whose error
        // is about (omega dt)^2 / 12 of the harmonics it differentiates (below 1e-3 with 2 deg steps).
        const auto fx = s.results["curves"][design]["force_x"].get<std::vector<double>>();
        const auto fy = s.results["curves"][design]["force_y"].get<std::vector<double>>();
        const double scale = std::max(scale_of(fx), scale_of(fy));
        for (int j = 1; j + 1 < kStates; ++j) {
            INFO("state " << j);
            const double ax = (x[j + 1] - 2 * x[j] + x[j - 1]) / (dt * dt);
            const double ay = (y[j + 1] - 2 * y[j] + y[j - 1]) / (dt * dt);
            CHECK(std::abs(M * ax + fx[j]) <= 2e-3 * scale);
            CHECK(std::abs(M * ay + fy[j]) <= 2e-3 * scale);
        }
    }
}

TEST_CASE("the description names its links, points and joints, with which body acts on which", "[solution]") {
    const Solution& s = solved().solution;
    CHECK(s.linkage == "slider-crank");
    REQUIRE(s.joints.size() == 5);
    auto acts = [&](const std::string& joint) {
        const equibal::JointInfo& j = s.joints[s.joint_index(joint)];
        return j.from + " on " + j.to + " (" + j.kind + ")";
    };
    CHECK(acts("O") == "ground on crank (revolute)");
    CHECK(acts("B") == "crank on coupler (revolute)");
    CHECK(acts("C") == "coupler on slider (revolute)");
    CHECK(acts("P") == "ground on slider (prismatic)");
    CHECK(acts("M") == "ground on crank (motor)");
    CHECK(s.links[s.link_index("coupler")].joints == std::vector<std::string>{"B", "C"});
    CHECK(s.links[s.link_index("coupler")].length == solved().problem.mechanism.slider_crank().coupler_length);
    CHECK(s.point("O").fixed);
    CHECK_FALSE(s.point("C").fixed);
    CHECK_THROWS_AS(s.joint_index("Q"), std::out_of_range);
    // Each joint's action screw is its components on its unit screws: at C, a force through C.
    const auto& load = s.balanced.joint_loads[s.joint_index("C")];
    for (int j = 0; j < s.states; j += 30) {
        const Vector2d f(load.components[0][j], load.components[1][j]);
        CHECK_THAT(load.action[j], equibal::test::AllClose(equibal::force_screw(s.point("C").positions[j], f), 1e-9));
        CHECK(load.force_magnitude[j] == Approx(f.norm()));
    }
}
