// The reports' sentences for every linkage (issue 23): each one that depends on the linkage is checked
// against the Solution's own data (its links, joints, guides and point positions), on every example, on a
// drag-link four-bar and on a six-bar whose driver is not called "crank". Each branch of the words is run on
// an input where it happens.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "examples.hpp"
#include "render/report/report.hpp"
#include "report_support.hpp"

using namespace equibal;
using namespace equibal::render;
using equibal::test::plain_of_markup;
using Catch::Matchers::Contains;

namespace {

Solution solved(const Problem& problem) {
    const PreparedProblem prepared = prepare(problem);
    return describe(prepared, balance(prepared, problem.settings.nu));
}

Report report_of(const Solution& s) {
    ReportInputs in;
    in.solution = &s;
    in.input_label = "a test";
    in.version = "test";
    return build_report(in);
}

// A Rich as text: its markup resolved and the plot shorthands of sub- and superscripts (figure captions keep
// them, "Π_{1}") dropped, so that "Π1" reads alike everywhere.
std::string plain(const Rich& r) {
    std::string text = plain_of_markup(r.pango());
    for (const std::string shorthand : {"_{", "^{"})
        for (std::size_t at = text.find(shorthand); at != std::string::npos; at = text.find(shorthand, at)) {
            const std::size_t close = text.find('}', at);
            if (close == std::string::npos) break;
            text.erase(close, 1);
            text.erase(at, 2);
        }
    return text;
}

std::string section_text(const Section& section) {
    std::string text;
    for (const Block& b : section.text) text += plain(b.paragraph) + "\n";
    return text;
}

// The one paragraph of a section that starts with `opening`.
std::string paragraph_starting(const Section& section, const std::string& opening) {
    for (const Block& b : section.text)
        if (const std::string p = plain(b.paragraph); p.rfind(opening, 0) == 0) return p;
    FAIL("no paragraph starts with " << opening);
    return "";
}

std::string caption_of(const Report& r, const std::string& figure) {
    for (const FigureItem& f : r.other_figures)
        if (f.name == figure) return plain(f.caption);
    for (const FigureItem& f : r.load_figures)
        if (f.name == figure) return plain(f.caption);
    FAIL("no figure " << figure);
    return "";
}

std::string driver_of(const Solution& s) {
    for (const JointInfo& j : s.joints)
        if (j.kind == "motor") return j.to;
    return "";
}

// A drag link: the ground link the shortest, so that both ground-pivoted links turn fully.
const char* const kDragLink = R"(name = "drag_link"
[mechanism]
linkage = "four_bar"
crank_pivot = [0.0, 0.0]
rocker_pivot = [0.1, 0.0]
crank_length = 0.3
coupler_length = 0.35
rocker_length = 0.32
assembly = "open"
speed_rpm = 120.0
[mass]
crank = 1.1
coupler = 0.9
rocker = 1.3
[design]
initial = [0.1, 0.15, 0.0, 0.1, 0.17, 0.0, 0.1, 0.16, 0.0]
lower = [0.0, -0.3, -0.3, 0.0, -0.35, -0.35, 0.0, -0.32, -0.32]
upper = [0.3, 0.3, 0.3, 0.35, 0.35, 0.35, 0.32, 0.32, 0.32]
[balancing]
states = 121
)";

// The Stephenson six-bar with its driver called "input".
std::string renamed_driver() {
    std::string text = test::read_bytes(std::string(EQUIBAL_SOURCE_DIR) + "/examples/stephenson_six_bar.toml");
    for (std::size_t at = text.find("\"crank\""); at != std::string::npos; at = text.find("\"crank\"", at))
        text.replace(at, 7, "\"input\"");
    const std::string name = "name = \"stephenson_six_bar\"";
    return text.replace(text.find(name), name.size(), "name = \"renamed_driver\"");
}

// A crank alone: one moving link, and no kinematic group.
const char* const kLoneCrank = R"(name = "lone"
[mechanism]
linkage = "planar"
speed_rpm = 60.0
driver = "crank"
ground = ["O"]
[mechanism.points]
O = [0.0, 0.0]
A = [0.1, 0.0]
[[link]]
name = "crank"
points = ["O", "A"]
mass = 1.0
[design]
initial = [0.01, 0.05, 0.0]
lower = [0.0, -0.1, -0.1]
upper = [0.1, 0.1, 0.1]
[balancing]
reference_length = ["O", "A"]
states = 73
)";

// Every solution the sentences are checked on: the examples, the drag link, the renamed driver, the lone
// crank.
const std::vector<Solution>& solutions() {
    static const std::vector<Solution> all = [] {
        std::vector<Solution> out;
        for (const test::SolvedExample& e : test::solved_examples()) out.push_back(e.solution);
        out.push_back(solved(io::parse_problem(kDragLink, "drag_link.toml")));
        out.push_back(solved(io::parse_problem(renamed_driver(), "renamed.toml")));
        out.push_back(solved(io::parse_problem(kLoneCrank, "lone.toml")));
        return out;
    }();
    return all;
}

const Solution& named(const std::string& name) {
    for (const Solution& s : solutions())
        if (s.name == name) return s;
    FAIL("no solution " << name);
    return solutions().front();
}

// The angle a link's first two points turn through over the turn, from the Solution's positions: the net
// angle and the range.
std::pair<double, double> turn_of(const Solution& s, const Link& link) {
    const NamedPoint &a = s.point(link.joints[0]), &b = s.point(link.joints[1]);
    double angle = 0.0, low = 0.0, high = 0.0;
    double previous = std::atan2(b.positions[0].y() - a.positions[0].y(), b.positions[0].x() - a.positions[0].x());
    for (std::size_t j = 1; j < a.positions.size(); ++j) {
        const double now = std::atan2(b.positions[j].y() - a.positions[j].y(), b.positions[j].x() - a.positions[j].x());
        double step = now - previous;
        while (step > std::numbers::pi) step -= 2.0 * std::numbers::pi;
        while (step < -std::numbers::pi) step += 2.0 * std::numbers::pi;
        angle += step;
        low = std::min(low, angle), high = std::max(high, angle);
        previous = now;
    }
    return {angle, high - low};
}

}  // namespace

TEST_CASE("report sentences: the kinematic groups said link by link, Pi1..Pi3 as the members they are", "[report][planar]") {
    for (const Solution& s : solutions()) {
        INFO(s.name);
        const Report r = report_of(s);
        const std::string groups = paragraph_starting(r.method, "Kinematic groups.");
        const std::string caption = caption_of(r, "coefficients");
        const std::string driver = driver_of(s);
        // Every moving link with two or more joints but the driver turns; every guide's link slides.
        bool any_turning = false;
        for (const Link& link : s.links) {
            if (link.name == driver || link.joints.size() < 2) continue;
            any_turning = true;
            CHECK_THAT(groups, Contains("the " + link.name + "'s"));
            CHECK_THAT(caption, Contains("the " + link.name + "'s"));
        }
        CHECK((groups.find("of each moving link but the " + driver + " (which turns at") != std::string::npos) == any_turning);
        CHECK((caption.find(" turning") != std::string::npos) == any_turning);
        CHECK(groups.find("the " + driver + "'s angular") == std::string::npos);
        for (const Guide& g : s.guides) {
            const std::string line = g.fixed() ? "along its guide fixed to the ground"
                                               : "along the " + g.carrier + "'s line (relative to the " + g.carrier + ")";
            CHECK_THAT(groups, Contains("the " + g.link + "'s " + line));
            CHECK_THAT(caption, Contains("the " + g.link + "'s sliding " + line));
        }
        CHECK((groups.find("of each slide's block along its line") != std::string::npos) == !s.guides.empty());
        // What x is, its symbols set as a formula (no "$" left), and what panel (b) shows.
        CHECK(paragraph_starting(r.method, "Dimensionless coefficients").find('$') == std::string::npos);
        const SeriesSummary& t = s.summary.torque;
        CHECK_THAT(caption, Contains(t.rounding(t.balanced.peak) ? "(b) is flat at zero" : "(b) is not flat"));
        // Pi_k is the member results.json marks as it, in words of its kind.
        for (const KinematicGroup& g : s.kinematic_groups) {
            if (g.paper.empty()) continue;
            const std::string what = g.kind == "angular_velocity"       ? "angular velocity over"
                                     : g.kind == "angular_acceleration" ? "angular acceleration over"
                                     : g.kind == "velocity_along_line"  ? "velocity along"
                                                                        : "acceleration along";
            const std::string sentence = "\u03A0" + g.paper.substr(2) + " is the " + g.link + "'s " + what;
            CHECK_THAT(groups, Contains(sentence));
            CHECK_THAT(caption, Contains(sentence));
        }
    }
}

TEST_CASE("report sentences: a lone crank has no kinematic groups, and a Pi that no member is is zero", "[report][planar]") {
    const Solution& lone = named("lone");
    CHECK(lone.kinematic_groups.empty());
    const Report r = report_of(lone);
    CHECK_THAT(paragraph_starting(r.method, "Kinematic groups."), Contains(": none here, for the crank turns at"));
    CHECK_THAT(caption_of(r, "coefficients"), Contains("groups of no link (none moves but the crank, at"));
    for (const DimensionlessState& c : lone.initial.coefficients) CHECK((c.Pi1 == 0.0 && c.Pi2 == 0.0 && c.Pi3 == 0.0));
    CHECK_THAT(section_text(r.design), Contains("The three variables of Eq. 1 set the one link's inertia;"));
    CHECK_THAT(section_text(report_of(named("shaper")).design), Contains("The nine variables of Eq. 1 set the three links' inertia;"));
    // A Pi that no member is (made so by hand: Pi3's mark taken off the four-bar's coupler) is said to be zero.
    Solution f = named("four_bar");
    for (KinematicGroup& g : f.kinematic_groups)
        if (g.paper == "Pi3") g.paper.clear();
    CHECK_THAT(paragraph_starting(report_of(f).method, "Kinematic groups."), Contains("and \u03A03 is zero."));
}

TEST_CASE("report sentences: the driver by its name, in Sec. 3.1 and the motor torque's caption", "[report][planar]") {
    const Solution& s = named("renamed_driver");
    CHECK(driver_of(s) == "input");
    const Report r = report_of(s);
    CHECK_THAT(caption_of(r, "motor_torque"), Contains("keep the input's speed constant"));
    CHECK_THAT(paragraph_starting(r.method, "Dimensionless coefficients"), Contains("the input's speed"));
    // Table 1's speed rows.
    std::string table;
    for (const Table::Row& row : r.parameters.rows) table += plain(row.cells[1]) + "\n";
    CHECK_THAT(table, Contains("input speed\n") && Contains("input angular speed\n"));
    std::string all = table + section_text(r.mechanism) + section_text(r.method) + caption_of(r, "motor_torque");
    CHECK(all.find("crank's") == std::string::npos);
    CHECK_THAT(section_text(r.mechanism), Contains("the input OA, driven at constant speed"));
}

TEST_CASE("report sentences: a drag link is a double crank, a crank-rocker's DC a rocker", "[report][four-bar]") {
    const std::string drag = section_text(report_of(named("drag_link")).mechanism);
    CHECK_THAT(drag, Contains("drag link"));
    CHECK_THAT(drag, Contains("a second crank"));
    CHECK_THAT(drag, !Contains("and a rocker"));
    // Independently: the ground link is the shortest, and DC's net angle over the turn is a whole turn.
    const Solution& d = named("drag_link");
    CHECK(std::abs(std::abs(turn_of(d, d.links[2]).first) - 2.0 * std::numbers::pi) < 1e-6);
    const Solution& f = named("four_bar");
    CHECK(std::abs(turn_of(f, f.links[2]).first) < 1e-6);
    const std::string rocker = section_text(report_of(f).mechanism);
    CHECK_THAT(rocker, Contains("and a rocker"));
    CHECK_THAT(rocker, !Contains("drag link"));
}

TEST_CASE("report sentences: a planar linkage's links as what they are, a rocker with its swing", "[report][planar]") {
    for (const Solution& s : solutions()) {
        if (s.linkage != "planar linkage") continue;
        INFO(s.name);
        const std::string text = section_text(report_of(s).mechanism);
        CHECK(text.find("the link ") == std::string::npos);
        const std::string driver = driver_of(s);
        // Its counts, in words for none and one (the lone crank: one moving link, one revolute pair, no slide).
        std::size_t revolutes = 0;
        for (const JointInfo& j : s.joints) revolutes += j.kind == "revolute" ? 1 : 0;
        auto counted = [](std::size_t n, const std::string& noun) {
            return n == 0 ? "no " + noun : n == 1 ? "one " + noun : std::to_string(n) + " " + noun + "s";
        };
        CHECK_THAT(text, Contains("A planar linkage of " + counted(s.links.size(), "moving link") + ", " +
                                  counted(revolutes, "revolute pair") + " and " + counted(s.guides.size(), "slide") +
                                  ": the " + driver + " "));
        for (const Link& link : s.links) {
            if (link.name == driver) continue;
            INFO(link.name);
            const auto guide = std::find_if(s.guides.begin(), s.guides.end(), [&](const Guide& g) { return g.link == link.name; });
            if (guide != s.guides.end()) {
                CHECK_THAT(text, Contains("the " + link.name + " " + link.joints.at(0) + ", sliding " +
                                          std::string(guide->fixed() ? "on a guide fixed to the ground"
                                                                     : "in the " + guide->carrier + "'s slot")));
                continue;
            }
            const auto pivot = std::find_if(link.joints.begin(), link.joints.end(), [&](const std::string& p) { return s.point(p).fixed; });
            if (pivot == link.joints.end()) {
                CHECK_THAT(text, Contains(link.joints.size() >= 3 ? "a coupler plate" : "a coupler"));
                continue;
            }
            const auto [net, swing] = turn_of(s, link);
            char degrees[32];
            std::snprintf(degrees, sizeof degrees, "%.1f degrees", swing * 180.0 / std::numbers::pi);
            const std::string pivoted = "pivoted to the ground at " + *pivot + ", ";
            if (std::abs(net) > std::numbers::pi) CHECK_THAT(text, Contains(pivoted + "a crank that turns fully"));
            else CHECK_THAT(text, Contains(pivoted + "a rocker swinging through " + degrees));
        }
    }
}

TEST_CASE("report sentences: point masses, slides and the force left, from the linkage", "[report][planar]") {
    for (const Solution& s : solutions()) {
        INFO(s.name);
        const Report r = report_of(s);
        const std::string mechanism = section_text(r.mechanism);
        // Three per designed link; one at each block with a mass (the paper's slider has none, the shaper's
        // two blocks have theirs).
        std::vector<std::string> blocks;
        bool all_designed = true;
        for (const Link& link : s.links) {
            all_designed = all_designed && link.design_block >= 0;
            if (link.design_block < 0 && link.mass > 0.0) blocks.push_back(link.name);
        }
        CHECK((mechanism.find("three per link (Sec. 2).") != std::string::npos) == all_designed);
        CHECK((mechanism.find("three per designed link (Sec. 2).") != std::string::npos) == (!all_designed && blocks.empty()));
        for (const std::string& b : blocks) CHECK_THAT(mechanism, Contains("the " + b + "'s"));
        if (blocks.size() > 1) CHECK_THAT(mechanism, Contains(" masses at their points."));
        if (blocks.size() == 1) CHECK_THAT(mechanism, Contains(" mass at its point."));
        const std::string loads = caption_of(r, "joint_loads");
        CHECK((loads.find(" and on the slides ") != std::string::npos) == (s.guides.size() > 1));
        CHECK((loads.find(" and on the slide ") != std::string::npos) == (s.guides.size() == 1));
        // The force left along a fixed guide is the mass that reciprocates with that guide's block.
        const std::string shaking = section_text(r.shaking);
        for (const Guide& g : s.guides) {
            const bool said = shaking.find("reciprocates with the " + g.link + ".") != std::string::npos;
            if (!g.fixed()) CHECK(!said);
        }
    }
    CHECK_THAT(section_text(report_of(named("shaper")).shaking), Contains("reciprocates with the ram."));
    CHECK_THAT(section_text(report_of(named("paper")).shaking), Contains("reciprocates with the slider."));
}

TEST_CASE("report sentences: the loads table's note on slides and the certificate's unit of length by name", "[report][planar]") {
    for (const Solution& s : solutions()) {
        INFO(s.name);
        const Report r = report_of(s);
        std::string notes;
        for (const Rich& n : r.loads_table.notes) notes += plain(n);
        CHECK((notes.find("the slide's couple is left out") != std::string::npos) == (s.guides.size() == 1));
        CHECK((notes.find("the slides' couples are left out") != std::string::npos) == (s.guides.size() > 1));
        // The optimiser measures the design in the presets' coupler length, in a planar file's longest link's.
        const Link* longest = &s.links.front();
        for (const Link& link : s.links)
            if (link.length > longest->length) longest = &link;
        const std::string unit = s.linkage == "planar linkage" ? longest->name + " length" : "coupler length";
        if (s.optimizer.global.find("KKT") != std::string::npos)
            CHECK_THAT(s.optimizer.global, Contains("f / f(z0) per " + unit + ")"));
    }
    CHECK_THAT(named("shaper").optimizer.global, Contains("per lever length"));
}
