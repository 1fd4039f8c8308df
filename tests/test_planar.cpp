// Any planar linkage from its drawing (issue 23): the presets through the planar path equal the presets; every
// load of the planar examples and of random linkages that turn fully equals an independent reference in
// absolute coordinates with Newton-Euler link by link (planar_reference.hpp); the power balance and the
// momentum theorem; and each refusal of a planar file on an input where it happens.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "core/model.hpp"
#include "io/mechanism_file.hpp"
#include "examples.hpp"
#include "planar_reference.hpp"

using namespace equibal;
using test::AbsoluteCoordinates;

namespace {

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

Problem example(const std::string& name) { return io::read_problem(std::string(EQUIBAL_SOURCE_DIR "/examples/") + name); }

std::vector<double> series(const std::vector<Screw>& screws, int k) {
    std::vector<double> out;
    for (const Screw& s : screws) out.push_back(s(k));
    return out;
}

// The series of one design, named, as results.json has them: the solver's and the reference's side by side.
struct SeriesPair {
    std::string name;
    std::vector<double> solver, reference;
};

// max |solver - reference| over the largest |value| of the reference series, or of `floor` where that is
// larger (a balanced curve can be zero to rounding: it is then measured against the initial design's).
double error_against(const SeriesPair& p, double floor) {
    double error = 0.0, largest = floor;
    for (std::size_t j = 0; j < p.solver.size(); ++j) {
        error = std::max(error, std::abs(p.solver[j] - p.reference[j]));
        largest = std::max(largest, std::abs(p.reference[j]));
    }
    return error / largest;
}

double largest(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

// The full set of kinematic groups against the reference's theta', theta'' per link and its blocks' rates
// along their lines, over omega, omega^2, x omega and x omega^2 (x the distance of the reference points in the
// reference's own positions): each to 1e-9 of its largest value. The set has every member it should, and the
// coefficients' Pi1..Pi3 are exactly three of its members.
void check_kinematic_groups(const Problem& problem, const Solution& s) {
    const PlanarLinkage l = preset_as_planar(problem.mechanism);
    const AbsoluteCoordinates reference(l);
    const double omega = problem.mechanism.omega();
    std::size_t expected = 2 * l.slides.size();
    for (std::size_t i = 0; i < l.links.size(); ++i)
        if (static_cast<int>(i) != l.driver && l.links[i].points.size() >= 2) expected += 2;
    REQUIRE(s.kinematic_groups.size() == expected);
    std::vector<std::vector<double>> want(s.kinematic_groups.size());
    std::optional<AbsoluteCoordinates::State> state;
    for (int j = 0; j < s.states; ++j) {
        const double phi = s.crank_angle_deg[static_cast<std::size_t>(j)] * std::numbers::pi / 180.0;
        state = reference.solve(phi, omega, state);
        REQUIRE(state);
        const double x = (reference.point(*state, l.reference_points[1]) - reference.point(*state, l.reference_points[0])).norm();
        for (std::size_t k = 0; k < s.kinematic_groups.size(); ++k) {
            const KinematicGroup& g = s.kinematic_groups[k];
            const auto link = std::find_if(l.links.begin(), l.links.end(), [&](const PlanarLink& q) { return q.name == g.link; });
            REQUIRE(link != l.links.end());
            const int i = static_cast<int>(link - l.links.begin());
            if (g.angular()) {
                const auto [w, alpha] = reference.turning(*state, i);
                want[k].push_back(g.acceleration() ? alpha / (omega * omega) : w / omega);
                continue;
            }
            const auto slide = std::find_if(l.slides.begin(), l.slides.end(), [&](const PlanarSlide& q) {
                return q.block == i && (q.along == kGroundBody ? g.carrier.empty()
                                                               : l.links[static_cast<std::size_t>(q.along)].name == g.carrier);
            });
            REQUIRE(slide != l.slides.end());
            const auto [v, a] = reference.line_rates(*state, static_cast<int>(slide - l.slides.begin()));
            want[k].push_back(g.acceleration() ? a / (x * omega * omega) : v / (x * omega));
        }
    }
    for (std::size_t k = 0; k < s.kinematic_groups.size(); ++k) {
        const KinematicGroup& g = s.kinematic_groups[k];
        INFO(s.name << ": " << g.name << " (" << g.description << ")");
        CHECK(error_against({g.name, g.values, want[k]}, 1e-3) <= 1e-9);
        const auto& c = s.initial.coefficients;
        for (int pi = 1; pi <= 3; ++pi) {
            if (g.paper != "Pi" + std::to_string(pi)) continue;
            for (std::size_t j = 0; j < c.size(); ++j)
                CHECK(g.values[j] == (pi == 1 ? c[j].Pi1 : pi == 2 ? c[j].Pi2 : c[j].Pi3));
        }
    }
}

// Every series of both designs against the reference, at every state; the solver's power and momentum too.
void check_against_reference(const Problem& problem, double tolerance = 1e-9) {
    const PreparedProblem p = prepare(problem);
    const BalancingResult r = balance(p, problem.settings.nu);
    const Solution s = describe(p, r);
    check_kinematic_groups(problem, s);
    const PlanarLinkage l = preset_as_planar(problem.mechanism);
    const AbsoluteCoordinates reference(l);
    const double omega = problem.mechanism.omega();
    std::vector<SeriesPair> initial_series;
    for (const DesignSolution* d : {&s.initial, &s.balanced}) {
        INFO(s.name << ", " << d->label << " design");
        const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(d->z.data(), static_cast<Eigen::Index>(d->z.size()));
        std::vector<SeriesPair> pairs = {{"torque", series(d->shaking, 0), {}},
                                         {"force_x", series(d->shaking, 1), {}},
                                         {"force_y", series(d->shaking, 2), {}},
                                         {"motor_torque", d->motor_torque, {}},
                                         {"power balance: motor power = dT/dt", {}, {}},
                                         {"momentum: torque = minus the links' rate of moment of momentum", series(d->shaking, 0), {}},
                                         {"momentum: force_x = minus the links' rate of momentum", series(d->shaking, 1), {}},
                                         {"momentum: force_y", series(d->shaking, 2), {}}};
        const std::size_t first_joint = pairs.size();
        for (std::size_t k = 0; k < s.joints.size(); ++k)
            for (std::size_t i = 0; i < s.joints[k].components.size(); ++i)
                pairs.push_back({s.joints[k].name + "." + s.joints[k].components[i], d->joint_loads[k].components[i], {}});
        double position_error = 0.0, size = 0.0;
        std::optional<AbsoluteCoordinates::State> previous;
        for (int j = 0; j < s.states; ++j) {
            const double phi = s.crank_angle_deg[static_cast<std::size_t>(j)] * std::numbers::pi / 180.0;
            previous = reference.solve(phi, omega, previous);
            REQUIRE(previous);
            for (std::size_t k = 0; k < l.points.size(); ++k) {
                const Vector2d expected = reference.point(*previous, static_cast<int>(k));
                position_error = std::max(position_error, (s.points[k].positions[static_cast<std::size_t>(j)] - expected).norm());
                size = std::max(size, expected.norm());
            }
            const AbsoluteCoordinates::Loads loads = reference.loads(*previous, z);
            const std::vector<double> values = {loads.shaking(0), loads.shaking(1), loads.shaking(2), loads.motor_torque,
                                                loads.power, loads.inertial(0), loads.inertial(1), loads.inertial(2)};
            for (std::size_t k = 0; k < values.size(); ++k) pairs[k].reference.push_back(values[k]);
            pairs[4].solver.push_back(d->motor_torque[static_cast<std::size_t>(j)] * omega);
            std::size_t column = first_joint;
            for (std::size_t k = 0; k < s.joints.size(); ++k) {
                const JointInfo& info = s.joints[k];
                if (info.kind == "motor") {
                    pairs[column++].reference.push_back(loads.motor_torque);
                } else if (info.kind == "revolute") {
                    const auto& all = reference.pairs();
                    const auto pair = std::find_if(all.begin(), all.end(), [&](const auto& q) { return q.name == info.name; });
                    REQUIRE(pair != all.end());
                    const Vector2d f = loads.pair_force[static_cast<std::size_t>(pair - all.begin())];
                    pairs[column++].reference.push_back(f.x());
                    pairs[column++].reference.push_back(f.y());
                } else {
                    const auto slide = std::find_if(l.slides.begin(), l.slides.end(), [&](const PlanarSlide& q) { return q.name == info.name; });
                    REQUIRE(slide != l.slides.end());
                    const auto index = static_cast<std::size_t>(slide - l.slides.begin());
                    pairs[column++].reference.push_back(loads.slide_normal[index]);
                    pairs[column++].reference.push_back(loads.slide_couple[index]);
                }
            }
        }
        CHECK(position_error <= 1e-12 * size);
        // A series that is zero (a point-mass block's couple, the pin force of a massless slider) is measured
        // against 1e-3 of the largest load of the initial design.
        const std::vector<SeriesPair>& initial = initial_series.empty() ? pairs : initial_series;
        double loads_scale = 0.0;
        for (const SeriesPair& q : initial) loads_scale = std::max(loads_scale, largest(q.reference));
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            INFO(pairs[k].name);
            const double floor = std::max(1e-3 * loads_scale, largest(initial[k].reference));
            CHECK(error_against(pairs[k], floor) <= tolerance);
        }
        if (initial_series.empty()) initial_series = pairs;
    }
}

// max |a - b| over the largest |value| of the series `scale` (the initial design's: a balanced curve can be
// zero to rounding).
double error_of(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& scale) {
    double error = 0.0, largest = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) error = std::max(error, std::abs(a[j] - b[j]));
    for (double v : scale) largest = std::max(largest, std::abs(v));
    return error / largest;
}

void check_same_results(const BalancingResult& a, const BalancingResult& b, double tolerance) {
    REQUIRE(a.z_balanced.size() == b.z_balanced.size());
    const double box = std::max(1.0, b.z_balanced.cwiseAbs().maxCoeff());
    CHECK((a.z_balanced - b.z_balanced).cwiseAbs().maxCoeff() <= tolerance * box);
    const Curves& scale = b.initial;
    for (const auto& [x, y] : {std::pair{&a.initial, &b.initial}, std::pair{&a.balanced, &b.balanced}}) {
        CHECK(error_of(x->torque, y->torque, scale.torque) <= tolerance);
        CHECK(error_of(x->force_x, y->force_x, scale.force_x) <= tolerance);
        CHECK(error_of(x->force_y, y->force_y, scale.force_y) <= tolerance);
        CHECK(error_of(x->motor_torque, y->motor_torque, scale.motor_torque) <= tolerance);
        CHECK(error_of(x->joint_actions, y->joint_actions, scale.joint_actions) <= tolerance);
    }
}

}  // namespace

TEST_CASE("planar: the presets through the planar path equal the presets", "[planar]") {
    for (const std::string file : {"paper.toml", "four_bar.toml", "offset.toml", "heavy_slider.toml"}) {
        INFO(file);
        const Problem problem = example(file);
        LinkageModel planar = linkage_model(problem.mechanism);
        planar.kinematics = planar_kinematics;
        const PreparedProblem compiled = prepare(problem), through_planar = prepare(problem, planar);
        const KinematicData &a = compiled.kinematics, &b = through_planar.kinematics;
        REQUIRE(a.position.size() == b.position.size());
        double scale = 0.0, error = 0.0, group_error = 0.0;
        for (std::size_t k = 0; k < a.position.size(); ++k) {
            scale = std::max(scale, a.position[k].norm());
            error = std::max(error, (a.position[k] - b.position[k]).norm());
        }
        CHECK(error <= 1e-12 * scale);
        for (std::size_t j = 0; j < a.kinematic_groups.size(); ++j)
            group_error = std::max({group_error, std::abs(a.kinematic_groups[j].Pi1 - b.kinematic_groups[j].Pi1),
                                    std::abs(a.kinematic_groups[j].Pi2 - b.kinematic_groups[j].Pi2),
                                    std::abs(a.kinematic_groups[j].Pi3 - b.kinematic_groups[j].Pi3)});
        CHECK(group_error <= 1e-10);
        check_same_results(balance(through_planar, problem.settings.nu), balance(compiled, problem.settings.nu), 1e-12);
    }
}

TEST_CASE("planar: the paper's case as a planar file gives the paper's results", "[planar]") {
    const BalancingResult planar = balance(example("paper_planar.toml"));
    const BalancingResult paper = balance(Problem{});
    check_same_results(planar, paper, 1e-10);
    CHECK(planar.objective_balanced == Approx(paper.objective_balanced).epsilon(1e-9));
}

TEST_CASE("planar: every load of the examples equals the absolute-coordinate Newton-Euler reference", "[planar]") {
    for (const std::string file : {"stephenson_six_bar.toml", "watt_six_bar.toml", "shaper.toml", "paper_planar.toml",
                                   "paper.toml", "four_bar.toml", "offset.toml"}) {
        INFO(file);
        check_against_reference(example(file));
    }
}

TEST_CASE("planar: every example's kinematic groups equal the reference's, and the presets' Pi1..Pi3 are the paper's", "[planar]") {
    for (const test::SolvedExample& e : test::solved_examples()) {
        INFO(e.file);
        check_kinematic_groups(example(e.file), e.solution);
    }
    // The paper's groups (Sec. 3.1) and the four-bar's, as the full set's members they are.
    const std::map<std::string, std::vector<std::string>> paper = {
        {"paper.toml", {"slider_velocity_along_line", "slider_acceleration_along_line", "coupler_angular_acceleration"}},
        {"paper_planar.toml", {"slider_velocity_along_line", "slider_acceleration_along_line", "coupler_angular_acceleration"}},
        {"four_bar.toml", {"rocker_angular_velocity", "rocker_angular_acceleration", "coupler_angular_acceleration"}}};
    for (const auto& [file, members] : paper) {
        INFO(file);
        const auto e = std::find_if(test::solved_examples().begin(), test::solved_examples().end(),
                                    [&](const test::SolvedExample& x) { return x.file == file; });
        REQUIRE(e != test::solved_examples().end());
        std::vector<std::string> named(3);
        for (const KinematicGroup& g : e->solution.kinematic_groups)
            if (!g.paper.empty()) named[static_cast<std::size_t>(g.paper.back() - '1')] = g.name;
        CHECK(named == members);
    }
}

namespace {

// A [design] table for links of these lengths: a random z0 off every link axis, a box of a link length.
std::string design_table(std::mt19937& rng, const std::vector<double>& lengths) {
    auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    std::ostringstream initial, lower, upper;
    initial.precision(17), lower.precision(17), upper.precision(17);
    for (std::size_t k = 0; k < lengths.size(); ++k) {
        const double l = lengths[k];
        const char* comma = k == 0 ? "" : ", ";
        initial << comma << uniform(0.1, 0.5) * l << ", " << uniform(-0.5, 1.0) * l << ", " << uniform(-0.3, 0.3) * l;
        lower << comma << 0.0 << ", " << -l << ", " << -l;
        upper << comma << l << ", " << 1.5 * l << ", " << l;
    }
    return "[design]\ninitial = [" + initial.str() + "]\nlower = [" + lower.str() + "]\nupper = [" + upper.str() + "]\n";
}

// A shaper's drive with random dimensions: crank OA (O anywhere), a block at A in the slot of a lever QR,
// a rod RS to a ram at S on a tilted ground guide; with `designed_block`, the block is a link with a second
// point K (it then has design variables and its direction constraint on the moving lever).
std::string random_shaper(std::mt19937& rng, bool designed_block) {
    auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const Vector2d O(uniform(-0.2, 0.2), uniform(-0.2, 0.2));
    const double d = uniform(0.2, 0.4), r = uniform(0.2, 0.7) * d, lever = uniform(1.1, 1.6) * (d + r);
    const Vector2d Q = O + Vector2d(uniform(-0.05, 0.05), -d);
    const double phi = uniform(0.0, 2.0 * std::numbers::pi);
    const Vector2d A = O + r * Vector2d(std::cos(phi), std::sin(phi));
    const Vector2d R = Q + lever * (A - Q).normalized();
    // The guide above the lever's reach, the rod long enough to reach it from every lever position.
    const double tilt = uniform(-0.15, 0.15), height = Q.y() + lever + uniform(0.02, 0.08);
    const Vector2d u(std::cos(tilt), std::sin(tilt));
    const Vector2d G1 = Vector2d(O.x(), height) - 0.5 * u, G2 = Vector2d(O.x(), height) + 0.5 * u;
    const double rod = uniform(0.25, 0.4) * lever;
    // S on the guide, |S - R| = rod, ahead along u.
    const double along = u.dot(R - G1), off = cross(u, R - G1);
    const Vector2d S = G1 + (along + std::sqrt(rod * rod - off * off)) * u;
    std::ostringstream f;
    f.precision(17);
    auto point = [&](const char* name, const Vector2d& p) { f << name << " = [" << p.x() << ", " << p.y() << "]\n"; };
    f << "[mechanism]\nlinkage = \"planar\"\nspeed_rpm = " << uniform(30, 300)
      << "\ndriver = \"crank\"\nground = [\"O\", \"Q\", \"G1\", \"G2\"]\n[mechanism.points]\n";
    point("O", O), point("A", A), point("Q", Q), point("R", R), point("S", S), point("G1", G1), point("G2", G2);
    if (designed_block) point("K", A + 0.04 * Vector2d(std::cos(phi + 1.0), std::sin(phi + 1.0)));
    f << "[[link]]\nname = \"crank\"\npoints = [\"O\", \"A\"]\nmass = " << uniform(0.3, 2) << "\n";
    f << "[[link]]\nname = \"block\"\npoints = " << (designed_block ? "[\"A\", \"K\"]" : "[\"A\"]")
      << "\nmass = " << uniform(0.1, 1) << "\n";
    f << "[[link]]\nname = \"lever\"\npoints = [\"Q\", \"R\"]\nmass = " << uniform(1, 4) << "\n";
    f << "[[link]]\nname = \"rod\"\npoints = [\"R\", \"S\"]\nmass = " << uniform(0.3, 1.5) << "\n";
    f << "[[link]]\nname = \"ram\"\npoints = [\"S\"]\nmass = " << uniform(2, 10) << "\n";
    f << "[[slide]]\nblock = \"block\"\nalong = \"lever\"\nline = [\"Q\", \"R\"]\n";
    f << "[[slide]]\nblock = \"ram\"\nalong = \"ground\"\nline = [\"G1\", \"G2\"]\n";
    f << design_table(rng, designed_block ? std::vector<double>{r, 0.04, lever, rod} : std::vector<double>{r, lever, rod});
    f << "[balancing]\nstates = 73\nreference_length = [\"O\", \"Q\"]\n";
    return f.str();
}

// A Stephenson six-bar with random dimensions: a crank-rocker O-A-B-C, a coupler plate ABE and a dyad E-F-G.
std::string random_stephenson(std::mt19937& rng) {
    auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const double g = uniform(0.15, 0.3), a = uniform(0.15, 0.3) * g, b = uniform(0.8, 1.2) * g, c = uniform(0.6, 0.9) * g;
    const Vector2d O(0.0, 0.0), C(g, 0.0), A(a, 0.0);
    // B above the ground line where the circles about A (radius b) and C (radius c) meet.
    const double dx = g - a, along = (b * b - c * c + dx * dx) / (2.0 * dx), h = std::sqrt(std::max(b * b - along * along, 0.0));
    const Vector2d B = A + Vector2d(along, h);
    const Vector2d axis = (B - A).normalized();
    const Vector2d E = A + uniform(0.3, 0.7) * b * axis + uniform(0.1, 0.5) * b * rotate90(axis);
    const Vector2d G = E + Vector2d(uniform(-0.5, 0.5) * g, uniform(0.6, 1.0) * g);
    const double eg = (G - E).norm(), ef = uniform(0.9, 1.3) * eg, fg = uniform(0.5, 0.8) * eg;
    const Vector2d e = (G - E) / eg;
    const double t = (ef * ef - fg * fg + eg * eg) / (2.0 * eg), k = std::sqrt(std::max(ef * ef - t * t, 0.0));
    const Vector2d F = E + t * e + k * rotate90(e);
    std::ostringstream f;
    f.precision(17);
    auto point = [&](const char* name, const Vector2d& p) { f << name << " = [" << p.x() << ", " << p.y() << "]\n"; };
    f << "[mechanism]\nlinkage = \"planar\"\nspeed_rpm = " << uniform(30, 300)
      << "\ndriver = \"crank\"\nground = [\"O\", \"C\", \"G\"]\n[mechanism.points]\n";
    point("O", O), point("A", A), point("B", B), point("C", C), point("E", E), point("F", F), point("G", G);
    const char* links[][3] = {{"crank", "\"O\", \"A\"", ""}, {"coupler", "\"A\", \"B\", \"E\"", ""}, {"rocker", "\"C\", \"B\"", ""},
                              {"connector", "\"E\", \"F\"", ""}, {"output", "\"G\", \"F\"", ""}};
    for (const auto& link : links) f << "[[link]]\nname = \"" << link[0] << "\"\npoints = [" << link[1] << "]\nmass = " << uniform(0.2, 2) << "\n";
    f << design_table(rng, {a, b, c, ef, fg});
    f << "[balancing]\nstates = 73\n";
    return f.str();
}

}  // namespace

TEST_CASE("planar: random linkages that turn fully equal the reference", "[planar]") {
    std::mt19937 rng(23);
    int accepted = 0, tried = 0;
    for (; accepted < 9 && tried < 300; ++tried) {
        const int kind = tried % 3;
        const std::string text = kind == 0 ? random_stephenson(rng) : random_shaper(rng, kind == 2);
        Problem problem;
        try {
            problem = io::parse_problem(text, "random.toml");
        } catch (const io::InputError&) {
            continue;  // it locks, or reaches a toggle: not a linkage that turns fully
        }
        INFO(text);
        check_against_reference(problem);
        ++accepted;
    }
    CHECK(accepted == 9);
}

namespace {

// The Stephenson six-bar example with one edit: `from` replaced by `to` (which must be found).
std::string edited(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = read_text(std::string(EQUIBAL_SOURCE_DIR "/examples/") + file);
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

std::string refusal(const std::string& text) {
    try {
        io::parse_problem(text, "bad.toml");
    } catch (const io::InputError& e) {
        const std::string message = e.what();
        CHECK(message.find('\n') == std::string::npos);
        CHECK(message.rfind("bad.toml", 0) == 0);
        return message;
    }
    FAIL("the file was accepted");
    return "";
}

// A four-bar as a planar file: pivots O and C, crank OA, coupler AB, rocker CB, at the drawn pose.
std::string planar_four_bar(const Vector2d& A, const Vector2d& B, double c = 0.2) {
    std::ostringstream f;
    f.precision(17);
    f << "[mechanism]\nlinkage = \"planar\"\nspeed_rpm = 60\ndriver = \"crank\"\nground = [\"O\", \"C\"]\n"
      << "[mechanism.points]\nO = [0, 0]\nA = [" << A.x() << ", " << A.y() << "]\nB = [" << B.x() << ", " << B.y()
      << "]\nC = [" << c << ", 0]\n"
      << "[[link]]\nname = \"crank\"\npoints = [\"O\", \"A\"]\nmass = 1\n"
      << "[[link]]\nname = \"coupler\"\npoints = [\"A\", \"B\"]\nmass = 1\n"
      << "[[link]]\nname = \"rocker\"\npoints = [\"C\", \"B\"]\nmass = 1\n"
      << "[design]\ninitial = [0, 0, 0, 0, 0, 0, 0, 0, 0]\nlower = [0, -1, -1, 0, -1, -1, 0, -1, -1]\n"
      << "upper = [1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
    return f.str();
}

}  // namespace

TEST_CASE("planar: every refusal of a planar file, one line each", "[planar]") {
    const std::string six = "stephenson_six_bar.toml", shaper = "shaper.toml";
    CHECK_THAT(refusal(edited(six, "G = [", "Z = [9, 9]\nG = [")),
               Catch::Contains("mechanism.points.Z: is in no link and not on the ground"));
    CHECK_THAT(refusal(edited(six, "points = [\"O\", \"A\"]", "points = [\"O\", \"X\"]")),
               Catch::Contains("link[0].points[1]: names no point: \"X\""));
    CHECK_THAT(refusal(edited(six, "name = \"rocker\"", "name = \"crank\"")),
               Catch::Contains("link[2].name: repeats the link name \"crank\""));
    CHECK_THAT(refusal(edited(six, "points = [\"E\", \"F\"]", "points = [\"E\", \"E\"]")),
               Catch::Contains("link[3].points[1]: repeats the point \"E\""));
    CHECK_THAT(refusal(edited(shaper, "[[slide]]\nblock = \"block\"\nalong = \"lever\"\nline = [\"Q\", \"R\"]\n", "")),
               Catch::Contains("has one point but is the block of no [[slide]]"));
    CHECK_THAT(refusal(edited(six, "driver = \"crank\"", "driver = \"coupler\"")),
               Catch::Contains("which must be a ground point"));
    CHECK_THAT(refusal(edited(six, "points = [\"G\", \"F\"]", "points = [\"G\", \"F\", \"E\"]")),
               Catch::Contains("mobility one, got 3 n - 2 (revolute pairs + slides) = 3 * 5 - 2 (8 + 0) = -1"));
    CHECK_THAT(refusal(edited(shaper, "S = [0.287635363573546, 0.25]", "S = [0.287635363573546, 0.26]")),
               Catch::Contains("slide[1].block: the block's first point S is"));
    CHECK_THAT(refusal(edited(shaper, "G2 = [0.4, 0.25]", "G2 = [-0.4, 0.25]")),
               Catch::Contains("slide[1].line: the line runs through two coincident points"));
    // The design's reach in the optimiser's unit, the longest link's (the lever's 0.5 m), named as such.
    CHECK_THAT(refusal(edited(shaper, "upper = [0.1, 0.1, 0.1, 0.5,", "upper = [0.1, 0.1, 0.1, 6e8,")),
               Catch::Contains("design.upper[3] (r2): must be within 1e+09 lever lengths of 0 (|z| <= 5e+08 m)"));
    // Coupler and rocker folded onto the ground line at the drawn pose: the constraints are degenerate.
    CHECK_THAT(refusal(planar_four_bar({0.05, 0.0}, {0.35, 0.0}, 0.2)), Catch::Contains("redundant or inconsistent"));
    // Non-Grashof (0.15 + 0.12 + ... ): the crank cannot pass half a turn.
    {
        const Vector2d A(0.15, 0.0), C(0.2, 0.0);
        const double b = 0.1, c = 0.12, d = (C - A).norm(), along = (b * b - c * c + d * d) / (2 * d);
        const Vector2d B = A + Vector2d(along, std::sqrt(b * b - along * along));
        CHECK_THAT(refusal(planar_four_bar(A, B)), Catch::Contains("locks at crank angle"));
    }
    // A change-point parallelogram (0.1 + 0.2 = 0.1 + 0.2): it folds flat at half a turn from its pose.
    CHECK_THAT(refusal(planar_four_bar({0.0, 0.1}, {0.2, 0.1})), Catch::Contains("toggle"));
    // Nine designed links: beyond the capacity of z.
    {
        std::string text = read_text(EQUIBAL_SOURCE_DIR "/examples/stephenson_six_bar.toml");
        for (int k = 0; k < 4; ++k) text += "\n[[link]]\nname = \"extra" + std::to_string(k) + "\"\npoints = [\"O\", \"A\"]\nmass = 1\n";
        CHECK_THAT(refusal(text), Catch::Contains("9 links with two or more points; at most 8 can be designed"));
    }
}
