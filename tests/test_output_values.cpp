// Outputs tested by their values: every series of every curve figure read back from what the plot layer
// drew and compared with results.json; every percentage printed in a panel, in Table 3 and in Table 5
// computed here again from results.json's curves; and each branch of the report's sentences on an input
// where it happens. The expected numbers come from the written curves, not from the summary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <cairo.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/results.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/handles.hpp"
#include "render/plot/numbers.hpp"
#include "render/plot/plot.hpp"
#include "render/report/report.hpp"
#include "report_support.hpp"

using namespace equibal;
using namespace equibal::render;
using nlohmann::json;
using test::plain_of_markup;

namespace {

// One solved input: the description, its front and results.json parsed.
struct Case {
    Solution solution;
    std::vector<ParetoPoint> front;
    json results;
};

// The shipped examples and the paper's case, with overrides; solved once per test binary.
const Case& solved(const std::string& file, std::optional<double> nu = std::nullopt,
                   std::optional<int> states = std::nullopt, int nu_steps = 11) {
    static std::map<std::string, Case> cache;
    const std::string key = file + "|" + (nu ? std::to_string(*nu) : "-") + "|" + (states ? std::to_string(*states) : "-") +
                            "|" + std::to_string(nu_steps);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    Problem problem = file == "paper" ? io::paper_problem()
                      : file.find('\n') != std::string::npos
                          ? io::parse_problem(file, "inline.toml")
                          : io::read_problem(std::string(EQUIBAL_SOURCE_DIR) + "/examples/" + file);
    io::apply_overrides(problem, nu, states);
    const PreparedProblem prepared = prepare(problem);
    Case c;
    c.solution = describe(prepared, balance(prepared, problem.settings.nu));
    c.front = pareto_front(prepared, nu_steps);
    c.results = json::parse(io::results_json(c.solution));
    return cache.emplace(key, std::move(c)).first->second;
}

struct Input {
    const char* file;
    std::optional<double> nu;
    const char* label;
};
const Input kInputs[] = {{"paper", std::nullopt, "the paper"},
                         {"paper", 1.0, "the paper, nu = 1"},
                         {"offset.toml", std::nullopt, "offset, nu = 0.5"},
                         {"offset.toml", 1.0, "offset, nu = 1"},
                         {"offset.toml", 0.0, "offset, nu = 0"},
                         {"heavy_slider.toml", std::nullopt, "heavy slider"},
                         {"four_bar.toml", std::nullopt, "four-bar"}};

// ---------------------------------------------------------------------------------------------------------
// Expected values, from results.json's curves alone.

std::vector<double> curve(const Case& c, const std::string& design, const std::string& key) {
    return c.results["curves"][design][key].get<std::vector<double>>();
}

// |force| at a joint (or the motor's torque) per state, from its written components.
std::vector<double> joint_curve(const Case& c, const std::string& design, const JointInfo& joint) {
    const json& comps = c.results["curves"][design]["joints"][joint.name];
    std::vector<double> out;
    for (std::size_t i = 0; i < comps.begin()->size(); ++i) {
        if (joint.kind == "motor") out.push_back(comps["torque"][i].get<double>());
        else if (joint.kind == "revolute") out.push_back(std::hypot(comps["fx"][i].get<double>(), comps["fy"][i].get<double>()));
        else out.push_back(std::fabs(comps["normal_force"][i].get<double>()));
    }
    return out;
}

double peak_by_hand(const std::vector<double>& v) {
    double p = 0.0;
    for (double x : v) p = std::max(p, std::fabs(x));
    return p;
}

// Over the 360 distinct poses: the last state (360 degrees) is the first pose again.
double rms_by_hand(const std::vector<double>& v) {
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) sum += v[i] * v[i];
    return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

// The rounding limit 1e-9 m L omega^2 (force) or 1e-9 m L^2 omega^2 (moment), L the longest link, from
// the mechanism's inputs in results.json.
double rounding_limit(const Case& c, bool moment) {
    double m = 0.0, omega = 0.0, length = 0.0;
    for (const Parameter& p : c.solution.parameters) {
        if (p.key == "total_mass_kg") m = p.values[0];
        if (p.key == "omega_rad_per_s") omega = p.values[0];
        if (!p.derived && p.unit == "m" && p.values.size() == 1 && p.key.find("_length_m") != std::string::npos)
            length = std::max(length, p.values[0]);
    }
    return 1e-9 * m * length * omega * omega * (moment ? length : 1.0);
}

// The expected change, as words: {"reduced", "65.93"}, {"increased", "61.15"}, {"unchanged", ""}, or
// {"increased", "from zero"}. Truncation by cutting the printed digits, not by the code's floor.
std::pair<std::string, std::string> expected_change(double initial, double balanced, double limit) {
    if (std::fabs(initial) <= limit && std::fabs(balanced) <= limit) return {"unchanged", ""};
    if (std::fabs(initial) <= limit) return {"increased", "from zero"};
    const double percent = 100.0 * (balanced / initial - 1.0);
    char digits[64];
    std::snprintf(digits, sizeof digits, "%.13f", std::fabs(percent));  // 13 decimals: 99.99999999999977 stays below 100
    std::string text(digits);
    text = text.substr(0, text.find('.') + 3);
    if (text == "0.00") return {"unchanged", ""};
    if (text == "100.00" && balanced != 0.0) text = "99.99";  // a fall to a non-zero value is below 100 %
    return {percent < 0 ? "reduced" : "increased", text};
}

// The same, as a table cell prints it: "−65.93 %", "+61.15 %", "unchanged", "from zero".
std::string expected_cell(double initial, double balanced, double limit) {
    const auto [verb, amount] = expected_change(initial, balanced, limit);
    if (verb == "unchanged") return "unchanged";
    if (amount == "from zero") return "from zero";
    return (verb == "reduced" ? "\u2212" : "+") + amount + "\u2009%";
}

// A value as a table cell prints it (the value computed here, the format the report's).
std::string expected_value(double value, double limit) {
    return std::fabs(value) <= limit ? "\u2248 0" : plain_of_markup(significant(value).pango());
}

std::string cell_text(const Rich& r) {
    std::string t = plain_of_markup(r.pango());
    // A formula "≈ 0" is set with spaces around its operator.
    if (t.find("\u2248") != std::string::npos) return "\u2248 0";
    return t;
}

// ---------------------------------------------------------------------------------------------------------
// What the figures drew

std::vector<DrawnPlot> drawn_plots(const Figure& f) {
    PlotRecorder recorder;
    SurfacePtr surface(cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, nullptr));
    CairoPtr cr(cairo_create(surface.get()));
    f.draw(cr.get());
    return recorder.plots();
}

const Figure& figure_named(const std::vector<Figure>& figures, const std::string& name) {
    for (const Figure& f : figures)
        if (f.name == name) return f;
    FAIL("no figure " << name);
    return figures.front();
}

bool same_colour(const Colour& a, const Colour& b) {
    return std::fabs(a.r - b.r) < 1e-9 && std::fabs(a.g - b.g) < 1e-9 && std::fabs(a.b - b.b) < 1e-9;
}

// The drawn series of a design (by its colour: what a reader tells them by), mapped back to data.
std::vector<std::pair<double, double>> data_of(const DrawnPlot& p, const Colour& colour) {
    std::vector<std::pair<double, double>> out;
    int found = 0;
    for (const DrawnSeries& s : p.series) {
        if (!same_colour(s.colour, colour)) continue;
        ++found;
        const Frame& f = p.frame;
        for (std::size_t i = 0; i < s.x.size(); ++i)
            out.emplace_back(f.x0 + (s.x[i] - f.box.x) / f.box.width * (f.x1 - f.x0),
                             f.y0 + (f.box.bottom() - s.y[i]) / f.box.height * (f.y1 - f.y0));
    }
    CHECK(found == 1);
    return out;
}

// A design's drawn series in `p`, mapped back to data, is the written (x, y), point by point, to 1e-9 of
// the axes' spans (what a reader can see is far coarser).
void check_xy(const DrawnPlot& p, const Colour& colour, const std::vector<double>& x, const std::vector<double>& y) {
    const auto data = data_of(p, colour);
    REQUIRE(data.size() == x.size());
    double worst_x = 0.0, worst_y = 0.0;
    for (std::size_t i = 0; i < data.size(); ++i) {
        worst_x = std::max(worst_x, std::fabs(data[i].first - x[i]));
        worst_y = std::max(worst_y, std::fabs(data[i].second - y[i]));
    }
    CHECK(worst_x <= 1e-9 * (p.frame.x1 - p.frame.x0));
    CHECK(worst_y <= 1e-9 * (p.frame.y1 - p.frame.y0));
}

// Both designs' curves in `p` are the written curves, point by point, and its note states their change.
void check_panel(const DrawnPlot& p, const std::vector<double>& angle, const std::vector<double>& initial,
                 const std::vector<double>& balanced, double limit) {
    const double range = std::max(peak_by_hand(initial), peak_by_hand(balanced)) + 1e-300;
    for (const auto& [colour, expected] : {std::pair{kInitialColour, &initial}, std::pair{kBalancedColour, &balanced}}) {
        const auto data = data_of(p, colour);
        REQUIRE(data.size() == expected->size());
        double worst_x = 0.0, worst_y = 0.0;
        for (std::size_t i = 0; i < data.size(); ++i) {
            worst_x = std::max(worst_x, std::fabs(data[i].first - angle[i]));
            worst_y = std::max(worst_y, std::fabs(data[i].second - (*expected)[i]));
        }
        CHECK(worst_x < 1e-9);
        CHECK(worst_y < 1e-9 * range);
    }
    const auto [verb, amount] = expected_change(peak_by_hand(initial), peak_by_hand(balanced), limit);
    REQUIRE_FALSE(p.notes.empty());
    CHECK(p.notes[0] == "peak " + (verb == "increased" ? "<b>" + verb + "</b>" : verb));
    if (amount.empty()) CHECK(p.notes.size() == 1);
    else CHECK(p.notes.at(1) == (amount == "from zero" ? amount : "by " + amount + "\u2009%"));
}

std::string report_text(const Report& r) {
    std::string text;
    for (const Rich& h : r.highlights) text += plain_of_markup(h.pango()) + "\n";
    for (const Section* s : r.sections())
        for (const Block& b : s->text) text += plain_of_markup(b.paragraph.pango()) + "\n";
    std::vector<const FigureItem*> figures = {&r.fig3, &r.pareto_figure};
    for (const FigureItem& f : r.other_figures) figures.push_back(&f);
    for (const FigureItem& f : r.load_figures) figures.push_back(&f);
    for (const FigureItem* f : figures) text += plain_of_markup(f->caption.pango()) + "\n";
    for (const Table* t : {&r.shaking_table, &r.pareto_table, &r.loads_table})
        for (const Table::Row& row : t->rows)
            for (const Rich& cell : row.cells) text += plain_of_markup(cell.pango()) + " | ";
    return text;
}

Report report_of(const Case& c) {
    ReportInputs in;
    in.solution = &c.solution;
    in.front = &c.front;
    in.input_label = "test";
    in.input_text = "";
    in.paper_case = false;
    in.version = "test";
    return build_report(in);
}

std::string loads_paragraph(const Report& r) { return plain_of_markup(r.loads.text.at(0).paragraph.pango()); }

}  // namespace

TEST_CASE("figures by value: every curve panel draws results.json's curves, its note their change",
          "[figures][values]") {
    for (const Input& input : kInputs) {
        INFO(input.label);
        const Case& c = solved(input.file, input.nu);
        const Solution& s = c.solution;
        const std::vector<double> angle = c.results["curves"]["crank_angle_deg"].get<std::vector<double>>();
        const std::vector<Figure> figures = solution_figures(s);
        const char* keys[3] = {"torque", "force_x", "force_y"};
        // Fig. 3's row of three and its panels alone.
        const std::vector<DrawnPlot> row = drawn_plots(figure_named(figures, "fig3"));
        REQUIRE(row.size() == 3);
        const char* singles[3] = {"fig3a_torque", "fig3b_force_x", "fig3c_force_y"};
        for (int k = 0; k < 3; ++k) {
            INFO(keys[k]);
            CHECK(row[k].panel_label == std::string("(") + static_cast<char>('a' + k) + ")");
            const std::vector<double> a = curve(c, "initial", keys[k]), b = curve(c, "balanced", keys[k]);
            check_panel(row[k], angle, a, b, rounding_limit(c, k == 0));
            const std::vector<DrawnPlot> single = drawn_plots(figure_named(figures, singles[k]));
            REQUIRE(single.size() == 1);
            check_panel(single[0], angle, a, b, rounding_limit(c, k == 0));
        }
        const std::vector<DrawnPlot> motor = drawn_plots(figure_named(figures, "motor_torque"));
        REQUIRE(motor.size() == 1);
        check_panel(motor[0], angle, curve(c, "initial", "motor_torque"), curve(c, "balanced", "motor_torque"),
                    rounding_limit(c, true));
        // One panel per joint that carries a force, named in its y label.
        const std::vector<DrawnPlot> joints = drawn_plots(figure_named(figures, "joint_loads"));
        std::size_t panel = 0;
        for (const JointInfo& j : s.joints) {
            if (j.kind == "motor") continue;
            INFO("joint " << j.name);
            REQUIRE(panel < joints.size());
            const DrawnPlot& p = joints[panel++];
            CHECK(p.y_label.find(" " + j.name + " [N]") != std::string::npos);
            check_panel(p, angle, joint_curve(c, "initial", j), joint_curve(c, "balanced", j), rounding_limit(c, false));
        }
        CHECK(panel == joints.size());
        // fig3.tex states the same changes.
        const std::string tex = fig3_tex(s);
        for (int k = 0; k < 3; ++k) {
            const auto [verb, amount] = expected_change(peak_by_hand(curve(c, "initial", keys[k])),
                                                        peak_by_hand(curve(c, "balanced", keys[k])),
                                                        rounding_limit(c, k == 0));
            // Two lines, as fig3.pdf's note: "peak <verb>" (a rise in bold) and "by <amount> %".
            CHECK_THAT(tex, Catch::Matchers::Contains("{peak " + (verb == "increased" ? "\\textbf{increased}" : verb) + "}"));
            if (!amount.empty())
                CHECK_THAT(tex, Catch::Matchers::Contains(amount == "from zero" ? "{from zero}" : "{by " + amount + "\\,\\%}"));
        }
        CHECK(tex.find("by $-$") == std::string::npos);
    }
}

TEST_CASE("figures by value: the force's locus, the centre of mass and the coefficients", "[figures][values]") {
    for (const Input& input : kInputs) {
        INFO(input.label);
        const Case& c = solved(input.file, input.nu);
        const std::vector<Figure> figures = solution_figures(c.solution);
        const std::vector<double> angle = c.results["curves"]["crank_angle_deg"].get<std::vector<double>>();
        for (const auto& [design, colour] : {std::pair{"initial", kInitialColour}, std::pair{"balanced", kBalancedColour}}) {
            INFO(design);
            const std::vector<DrawnPlot> polar = drawn_plots(figure_named(figures, "shaking_force_polar"));
            REQUIRE(polar.size() == 1);
            check_xy(polar[0], colour, curve(c, design, "force_x"), curve(c, design, "force_y"));
            const std::vector<DrawnPlot> com = drawn_plots(figure_named(figures, "centre_of_mass"));
            REQUIRE(com.size() == 1);
            std::vector<double> gx, gy;
            for (const json& g : c.results["geometry"][design]["centre_of_mass"]) gx.push_back(g[0]), gy.push_back(g[1]);
            check_xy(com[0], colour, gx, gy);
            const std::vector<DrawnPlot> coefficients = drawn_plots(figure_named(figures, "coefficients"));
            REQUIRE(coefficients.size() == 4);
            check_xy(coefficients[0], colour, angle, curve(c, design, "force_coefficient"));
            check_xy(coefficients[1], colour, angle, curve(c, design, "torque_coefficient"));
        }
        // (c) the velocity groups and (d) the acceleration groups: each curve is results.json's group of its
        // link, in the colour the legend gives that link in both panels.
        const std::vector<DrawnPlot> coefficients = drawn_plots(figure_named(figures, "coefficients"));
        const json& groups = c.results["curves"]["kinematic_groups"];
        std::size_t drawn_count = 0;
        for (const bool acceleration : {false, true}) {
            const DrawnPlot& panel = coefficients[acceleration ? 3 : 2];
            for (const DrawnSeries& drawn : panel.series) {
                INFO(drawn.label);
                const auto group = std::find_if(groups.begin(), groups.end(), [&](const json& g) {
                    const std::string kind = g["kind"];
                    return drawn.label.rfind(g["link"].get<std::string>(), 0) == 0 &&
                           (kind.find("acceleration") != std::string::npos) == acceleration;
                });
                REQUIRE(group != groups.end());
                // The legend names the Pi that the group is, as results.json's "paper" says.
                if (group->contains("paper"))
                    CHECK(drawn.label.find("\u03A0_{" + (*group)["paper"].get<std::string>().substr(2) + "}") != std::string::npos);
                check_xy(panel, drawn.colour, angle, (*group)["values"].get<std::vector<double>>());
                const DrawnPlot& other = coefficients[acceleration ? 2 : 3];
                CHECK(std::any_of(other.series.begin(), other.series.end(),
                                  [&](const DrawnSeries& o) { return o.label == drawn.label && same_colour(o.colour, drawn.colour); }));
                ++drawn_count;
            }
        }
        CHECK(drawn_count == groups.size());
        // Each axis names the kinds of group it plots: turning (omega_i), sliding (v / x omega), or both.
        bool turning = false, sliding = false;
        for (const json& g : groups) (g.contains("carrier") ? sliding : turning) = true;
        for (const DrawnPlot* panel : {&coefficients[2], &coefficients[3]}) {
            CHECK((panel->y_label.find("<i>i</i>") != std::string::npos) == turning);
            CHECK((panel->y_label.find("<i>x</i>") != std::string::npos) == sliding);
        }
    }
}

TEST_CASE("report by value: Table 3 and Table 5 cell by cell from results.json's curves", "[report][values]") {
    for (const Input& input : kInputs) {
        INFO(input.label);
        const Case& c = solved(input.file, input.nu);
        const Solution& s = c.solution;
        const Report r = report_of(c);
        const char* keys[3] = {"torque", "force_x", "force_y"};
        REQUIRE(r.shaking_table.rows.size() == 3);
        for (int k = 0; k < 3; ++k) {
            INFO(keys[k]);
            const std::vector<Rich>& cells = r.shaking_table.rows[k].cells;
            REQUIRE(cells.size() == 7);
            const std::vector<double> a = curve(c, "initial", keys[k]), b = curve(c, "balanced", keys[k]);
            const double limit = rounding_limit(c, k == 0);
            CHECK(cell_text(cells[1]) == expected_value(peak_by_hand(a), limit));
            CHECK(cell_text(cells[2]) == expected_value(peak_by_hand(b), limit));
            CHECK(cell_text(cells[3]) == expected_cell(peak_by_hand(a), peak_by_hand(b), limit));
            CHECK(cell_text(cells[4]) == expected_value(rms_by_hand(a), limit));
            CHECK(cell_text(cells[5]) == expected_value(rms_by_hand(b), limit));
            CHECK(cell_text(cells[6]) == expected_cell(rms_by_hand(a), rms_by_hand(b), limit));
        }
        REQUIRE(r.loads_table.rows.size() == s.joints.size());
        for (std::size_t k = 0; k < s.joints.size(); ++k) {
            const JointInfo& j = s.joints[k];
            INFO("joint " << j.name);
            const std::vector<Rich>& cells = r.loads_table.rows[k].cells;
            REQUIRE(cells.size() == 9);
            CHECK(cell_text(cells[0]).rfind(j.name, 0) == 0);
            const std::vector<double> a = joint_curve(c, "initial", j), b = joint_curve(c, "balanced", j);
            const double limit = rounding_limit(c, j.kind == "motor");
            CHECK(cell_text(cells[2]) == expected_value(peak_by_hand(a), limit));
            CHECK(cell_text(cells[3]) == expected_value(peak_by_hand(b), limit));
            CHECK(cell_text(cells[4]) == expected_cell(peak_by_hand(a), peak_by_hand(b), limit));
            CHECK(cell_text(cells[5]) == expected_value(rms_by_hand(a), limit));
            CHECK(cell_text(cells[6]) == expected_value(rms_by_hand(b), limit));
            CHECK(cell_text(cells[7]) == expected_cell(rms_by_hand(a), rms_by_hand(b), limit));
        }
        // Nowhere a reduction by a negative number, nor a rise called a reduction.
        const std::string text = report_text(r);
        CHECK(text.find("reduced by \u2212") == std::string::npos);
        CHECK(text.find("reduced by -") == std::string::npos);
        CHECK(text.find("increased by \u2212") == std::string::npos);
    }
}

TEST_CASE("report sentences: a fall, a rise and a value that is rounding in both designs", "[report][values]") {
    // offset.toml at nu = 1: the moment is balanced at the cost of the force along y, which rises.
    const std::string rise = plain_of_markup(report_of(solved("offset.toml", 1.0)).highlights[2].pango());
    CHECK_THAT(rise, Catch::Matchers::Contains("increased by 61.15"));
    const std::string fall = plain_of_markup(report_of(solved("paper")).highlights[0].pango());
    CHECK_THAT(fall, Catch::Matchers::Contains("reduced by 99.99"));
    CHECK_THAT(fall, Catch::Matchers::Contains("134.602 \u2192"));
    CHECK_THAT(fall, Catch::Matchers::Contains("\u2248"));
    // Three states (0, 180 and 360 degrees): the torque is rounding in both designs.
    const Report three = report_of(solved("paper", std::nullopt, 3));
    const std::string torque = plain_of_markup(three.highlights[0].pango());
    CHECK_THAT(torque, Catch::Matchers::Contains("zero to rounding in both designs"));
    CHECK(cell_text(three.shaking_table.rows[0].cells[3]) == "unchanged");
}

TEST_CASE("report sentences: the force that remains, named by its newtons", "[report][values]") {
    // The paper: x keeps 964 N, along the slide.
    std::string text = plain_of_markup(report_of(solved("paper")).shaking.text.at(1).paragraph.pango());
    CHECK_THAT(text, Catch::Matchers::Contains("the force along x, with a peak of 964.1 N (34.06"));
    CHECK_THAT(text, Catch::Matchers::Contains("along the slide"));
    // Three states: y is rounding, x keeps its newtons; x is named.
    text = plain_of_markup(report_of(solved("paper", std::nullopt, 3)).shaking.text.at(1).paragraph.pango());
    CHECK_THAT(text, Catch::Matchers::Contains("the force along x"));
    // No slider mass, a heavy crank and wide bounds: at nu = 0 the force is balanced completely.
    const std::string links = R"(
[mechanism]
crank_length = 0.25
coupler_length = 0.4
speed_rpm = 500.0
[design]
lower = [0.0, -0.25, -0.25, 0.0, -0.4, -0.4]
upper = [0.5, 0.25, 0.25, 0.5, 0.4, 0.4]
)";
    const std::string full = "name = \"full\"\n" + links + R"(
initial = [0.1, 0.125, 0.0, 0.1, 0.2, 0.0]
[mass]
crank = 3.0
coupler = 1.0
slider = 0.0
[balancing]
nu = 0.0
)";
    text = plain_of_markup(report_of(solved(full)).shaking.text.at(1).paragraph.pango());
    CHECK_THAT(text, Catch::Matchers::Contains("No shaking force is left"));
    // A heavy coupler balanced for the moment alone (nu = 1): the larger force, along x, rises a little.
    const std::string rise = "name = \"rise\"\n" + links + R"(
initial = [0.1, 0.0, 0.0, 0.05, 0.0, 0.0]
[mass]
crank = 1.0
coupler = 3.0
slider = 0.0
[balancing]
nu = 1.0
)";
    const Case& c = solved(rise);
    REQUIRE(c.solution.summary.force_x.peak_change.trend == Trend::Rise);
    REQUIRE(c.solution.summary.force_x.balanced.peak > c.solution.summary.force_y.balanced.peak);
    text = plain_of_markup(report_of(c).shaking.text.at(1).paragraph.pango());
    CHECK_THAT(text, Catch::Matchers::Contains("the force along x"));
    CHECK_THAT(text, Catch::Matchers::Contains("100.49"));
    CHECK_THAT(text, Catch::Matchers::Contains("raised it"));
}

TEST_CASE("report sentences: the joint loads name the peaks that rise and those that fall most and least",
          "[report][values]") {
    for (const Input& input : kInputs) {
        INFO(input.label);
        const Case& c = solved(input.file, input.nu);
        const Solution& s = c.solution;
        // By hand: each joint's change of peak.
        std::vector<std::pair<double, std::string>> falls, rises;
        for (const JointInfo& j : s.joints) {
            if (j.kind == "motor") continue;
            const double a = peak_by_hand(joint_curve(c, "initial", j)), b = peak_by_hand(joint_curve(c, "balanced", j));
            const auto [verb, amount] = expected_change(a, b, rounding_limit(c, false));
            if (verb == "reduced") falls.emplace_back(100.0 * (b / a - 1.0), j.name);
            if (verb == "increased") rises.emplace_back(100.0 * (b / a - 1.0), j.name);
        }
        std::sort(falls.begin(), falls.end());  // most negative first
        std::sort(rises.rbegin(), rises.rend());  // largest first
        const std::string text = loads_paragraph(report_of(c));
        if (rises.empty()) {
            CHECK_THAT(text, Catch::Matchers::Contains("No joint's peak load rises"));
        } else {
            // The first named is a largest rise (ties keep the joints' order).
            const std::size_t at = text.find("The peak load rises at ");
            REQUIRE(at != std::string::npos);
            const std::string first = text.substr(at + 23, text.find(' ', at + 23) - at - 23);
            bool largest = false;
            for (const auto& r : rises) largest = largest || (r.second == first && r.first >= rises.front().first - 1e-9);
            CHECK(largest);
            for (const auto& r : rises) CHECK_THAT(text, Catch::Matchers::Contains(r.second + " ("));
        }
        if (falls.size() > 1) {
            CHECK_THAT(text, Catch::Matchers::Contains("It falls most at " + falls.front().second + " ("));
            CHECK_THAT(text, Catch::Matchers::Contains("and least at " + falls.back().second + " ("));
        } else if (falls.size() == 1) {
            CHECK_THAT(text, Catch::Matchers::Contains("It falls at " + falls.front().second + " ("));
        }
    }
    // The paper at nu = 1: the peaks at C and P rise (the coupler's mass moves towards C), O and B keep theirs.
    const std::string moment = loads_paragraph(report_of(solved("paper", 1.0)));
    CHECK_THAT(moment, Catch::Matchers::Contains("The peak load rises at C (coupler on slider, +18.72"));
    CHECK_THAT(moment, Catch::Matchers::Contains("The peaks at O and B are unchanged."));
    CHECK_THAT(moment, Catch::Matchers::Contains("Bearings are rated for the balanced peaks"));
    // The paper: O falls most (−65.93 %), B least (−7.76 %).
    const std::string paper = loads_paragraph(report_of(solved("paper")));
    CHECK_THAT(paper, Catch::Matchers::Contains("It falls most at O (ground on crank, \u221265.93"));
    CHECK_THAT(paper, Catch::Matchers::Contains("and least at B (crank on coupler, \u22127.76"));
}

TEST_CASE("report sentences: the motor's largest delivered power is max(tau omega), not max |tau| omega",
          "[report][values]") {
    const Case& c = solved("offset.toml");
    double delivered = 0.0, magnitude = 0.0;
    for (double tau : curve(c, "balanced", "motor_torque")) {
        delivered = std::max(delivered, tau * c.solution.omega);
        magnitude = std::max(magnitude, std::fabs(tau) * c.solution.omega);
    }
    REQUIRE(magnitude > 1.05 * delivered);  // the two differ for this input
    const std::string text = plain_of_markup(report_of(c).loads.text.at(1).paragraph.pango());
    CHECK_THAT(text, Catch::Matchers::Contains("to " + plain_of_markup(significant(delivered, 4).pango()) + " W"));
}

TEST_CASE("report sentences: the trade-off counts this run's optimum when its nu was not swept", "[report][values]") {
    // nu = 0.37 with a sweep of nu = 0 and 1 only: this run's optimum reaches both least coefficients.
    const Case& c = solved("paper", 0.37, std::nullopt, 2);
    std::string text;
    for (const Block& b : report_of(c).pareto.text) text += plain_of_markup(b.paragraph.pango()) + "\n";
    CHECK_THAT(text, Catch::Matchers::Contains("not one of them, is drawn as a point of its own"));
    CHECK_THAT(text, !Catch::Matchers::Contains("No optimum reaches both"));
    CHECK_THAT(text, Catch::Matchers::Contains("nothing is given up in either coefficient"));
    // The paper's sweep: nu = 0.1 to 0.9 share the utopia point; this run's is ringed.
    text.clear();
    for (const Block& b : report_of(solved("paper")).pareto.text) text += plain_of_markup(b.paragraph.pango()) + "\n";
    CHECK_THAT(text, Catch::Matchers::Contains("0.1 to 0.9 the optimum reaches"));
    CHECK_THAT(text, Catch::Matchers::Contains("is ringed"));
    // offset.toml: force and moment compete everywhere.
    text.clear();
    for (const Block& b : report_of(solved("offset.toml")).pareto.text) text += plain_of_markup(b.paragraph.pango()) + "\n";
    CHECK_THAT(text, Catch::Matchers::Contains("No optimum reaches both least coefficients at once"));
}

TEST_CASE("report sentences: why a variable has no effect, each reason where it holds", "[report][values]") {
    auto notes_of = [](const Case& c) {
        std::string text;
        for (const Rich& n : report_of(c).design_table.notes) text += plain_of_markup(n.pango()) + "\n";
        return text;
    };
    auto no_effect = [](const Case& c) {
        std::vector<std::string> names;
        for (const DesignVariable& v : c.solution.design)
            if (v.no_effect) names.push_back(v.name);
        return names;
    };
    // The paper: r1 alone, the crank at constant speed.
    const Case& paper = solved("paper");
    CHECK(no_effect(paper) == std::vector<std::string>{"r1"});
    CHECK_THAT(notes_of(paper), Catch::Matchers::Contains("turns at constant speed"));
    // nu = 0: r2 too, only the force counts.
    const Case& force = solved("paper", 0.0);
    CHECK(no_effect(force) == std::vector<std::string>{"r1", "r2"});
    CHECK_THAT(notes_of(force), Catch::Matchers::Contains("only the shaking force counts"));
    // nu = 1 with O at the origin: the crank's centre of mass turns about the origin.
    const Case& moment = solved("paper", 1.0);
    CHECK(no_effect(moment) == std::vector<std::string>{"r1", "xC1", "yC1"});
    CHECK_THAT(notes_of(moment), Catch::Matchers::Contains("passes through the origin"));
}

TEST_CASE("solve prints the changes the figures and reports print", "[cli][values]") {
    test::ScratchFolder folder("solve-values");
    for (const auto& [options, input] : {std::pair{" --nu 1", Input{"offset.toml", 1.0, ""}},
                                          std::pair{"", Input{"heavy_slider.toml", std::nullopt, ""}}}) {
        INFO(input.file << options);
        const test::ProgramRun r = folder.equibal(std::string("solve '") + EQUIBAL_SOURCE_DIR + "/examples/" + input.file +
                                                  "'" + options + " --out out");
        REQUIRE(r.exit_code == 0);
        const Case& c = solved(input.file, input.nu);
        const char* keys[3] = {"torque", "force_x", "force_y"};
        const char* rows[3] = {"  torque [N m]", "  force x [N]", "  force y [N]"};
        for (int k = 0; k < 3; ++k) {
            const std::vector<double> a = curve(c, "initial", keys[k]), b = curve(c, "balanced", keys[k]);
            std::string cell = expected_cell(peak_by_hand(a), peak_by_hand(b), rounding_limit(c, k == 0));
            cell = std::regex_replace(cell, std::regex("\u2212"), "-");
            cell = std::regex_replace(cell, std::regex("\u2009"), " ");
            const std::size_t line = r.out.find(rows[k]);
            REQUIRE(line != std::string::npos);
            const std::string text = r.out.substr(line, r.out.find('\n', line) - line);
            CHECK_THAT(text, Catch::Matchers::EndsWith(" " + cell));
        }
    }
}
