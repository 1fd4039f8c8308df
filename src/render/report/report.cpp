#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "../figures/figures.hpp"
#include "../plot/numbers.hpp"

namespace equibal::render {

namespace {

using std::string;
using M = Math;

// The paper's subscript of a link's centre of mass, x_C and y_C (Table 2's x_{C_1}): not the joint C.
constexpr const char* kCentreOfMass = "C";

// Symbols of the paper, as formulas.
M Pi(int k) { return M::sym("Pi", std::to_string(k)); }
M nu() { return M::mi("nu"); }
M omega() { return M::mi("omega"); }
M phi() { return M::mi("phi"); }
M tau_sh() { return M::sub(M::mi("tau"), M::mi("sh")); }
M F_sh(std::string_view axis = "") {
    return axis.empty() ? M::sub(M::mi("F"), M::mi("sh"))
                        : M::sub(M::mi("F"), M::row({M::mi("sh"), M::mo(","), M::mi(axis)}));
}
M z_bold() { return M::bold("z"); }
// x^2; a symbol with a subscript takes the 2 over its subscript (Pi_4^2, as TeX stacks them).
M squared(M x) {
    if (x.kind() == M::Kind::Sub) return M::subsup(x.children()[0], x.children()[1], M::mn("2"));
    return M::sup(std::move(x), M::mn("2"));
}
M dot(M x) { return M::over(std::move(x), "\u02D9"); }
M ddot(M x) { return M::over(std::move(x), "\u00A8"); }

// "x_C2" in the tool's variable names (r1, xC1, ...) as the paper writes them: r_1, x_{C_1}.
M variable_symbol(const string& name) {
    const std::size_t digit = name.find_first_of("0123456789");
    if (digit == string::npos) return M::mi(name);
    const string letters = name.substr(0, digit), index = name.substr(digit);
    if (letters.size() == 1) return M::sym(letters, index);
    return M::sub(M::mi(letters.substr(0, 1)), M::sub(M::mi(letters.substr(1)), M::mn(index)));
}

// A parameter's symbol ("l_1", "u_AC", "omega") as a formula.
M parameter_symbol(const string& symbol) {
    const std::size_t underscore = symbol.find('_');
    if (underscore == string::npos) return M::mi(symbol);
    return M::sym(symbol.substr(0, underscore), symbol.substr(underscore + 1));
}

// The description's prose with its $...$ runs of symbols set as formulas (solution.hpp, LinkageWords).
Rich linkage_prose(const string& text) {
    Rich r;
    std::size_t at = 0;
    while (at < text.size()) {
        const std::size_t open = text.find('$', at);
        if (open == string::npos) return r.text(text.substr(at));
        const std::size_t close = text.find('$', open + 1);
        if (close == string::npos) return r.text(text.substr(at));
        r.text(text.substr(at, open - at)).math(M::mi(text.substr(open + 1, close - open - 1)));
        at = close + 1;
    }
    return r;
}

// What goes before item i of n in "a, b and c".
string list_separator(std::size_t i, std::size_t n) { return i == 0 ? "" : i + 1 == n ? " and " : ", "; }

// "A, B and C" of formulas.
Rich symbol_list(const std::vector<string>& names) {
    Rich r;
    for (std::size_t i = 0; i < names.size(); ++i) r.text(list_separator(i, names.size())).math(M::named(names[i]));
    return r;
}

string minus_sign(string s) {
    string out;
    for (char c : s) out += c == '-' ? string("\u2212") : string(1, c);
    return out;
}

// Numbers of inputs as they were given: up to ten significant digits, no trailing zeros.
// A small count as a word ("six"), a larger one in digits.
string count_in_words(std::size_t n) {
    static const char* const kWords[] = {"no",    "one",  "two", "three", "four", "five",  "six",
                                         "seven", "eight", "nine", "ten",  "eleven", "twelve"};
    return n < std::size(kWords) ? kWords[n] : std::to_string(n);
}

string input_number(double v) { return minus_sign(fmt::format("{:.10g}", v == 0.0 ? 0.0 : v)); }

Rich power_of_ten(const string& mantissa, int exponent) {
    return Rich().math(M::row({M::mn(mantissa), M::mo("x"), M::sup(M::mn("10"), M::mn(std::to_string(exponent)))}));
}

// An input as input_number prints it, with a power of ten set as one (a mass of 1.64e-15 kg).
Rich input_value(double v) {
    const string text = fmt::format("{:.10g}", v == 0.0 ? 0.0 : v);
    const auto e = text.find('e');
    if (e == string::npos) return Rich().number(minus_sign(text));
    return power_of_ten(minus_sign(text.substr(0, e)), std::stoi(text.substr(e + 1)));
}

string unit_text(const string& unit) {
    if (unit == "1") return "\u2013";
    if (unit == "N m") return "N\u2009m";
    return unit;
}

Rich bracket_unit(const string& unit) { return Rich().number("[" + unit_text(unit) + "]"); }

// A change as a signed percentage ("−65.93 %", "+61.15 %"), "unchanged", or "from zero" (summary.hpp).
Rich change_cell(const Change& c) {
    return c.trend == Trend::Unchanged || std::isnan(c.percent) ? Rich(change_cell_text(c)) : Rich().number(change_cell_text(c));
}

// `value`, or "≈ 0" when it is rounding by the summary's one rule (summary.hpp): digits of rounding say
// nothing and change with every solver change.
Rich approx_zero() { return Rich().math(M::row({M::mo("\u2248"), M::mn("0")})); }
Rich value_or_zero(double value, double scale, int digits = 6) {
    if (scale > 0.0 && std::abs(value) <= kRoundingFraction * scale) return approx_zero();
    return significant(value, digits);
}
Rich value_of(const SeriesSummary& q, double value, int digits = 6) { return value_or_zero(value, q.scale, digits); }

// "reduced by 65.93 %", "increased by 61.15 %", "unchanged": a change in words, the number set as a number.
Rich change_phrase(const Change& c) {
    const ChangeWords w = change_words(c);
    Rich r(w.verb);
    if (w.amount.rfind("by ", 0) == 0) r.text(" by ").number(w.amount.substr(3));
    else if (!w.amount.empty()) r.text(" " + w.amount);
    return r;
}

// The note under the tables that states the rules once.
Rich rounding_rule_note() {
    return Rich("Changes are 100 (balanced / initial \u2212 1), negative for a fall, truncated to two decimals so "
                "that 99.999 % does not print as 100 %; below 0.01 % a change counts as unchanged. ")
        .append(approx_zero())
        .text(": zero to rounding, at most ")
        .math(M::sup(M::mn("10"), M::mn("\u22129")))
        .text(" of ")
        .math(M::row({M::mi("m"), M::mi("L"), M::sup(omega(), M::mn("2"))}))
        .text(" for a force and of ")
        .math(M::row({M::mi("m"), M::sup(M::mi("L"), M::mn("2")), M::sup(omega(), M::mn("2"))}))
        .text(" for a moment (")
        .math(M::mi("L"))
        .text(" the longest link); a change from such a value is not a ratio.");
}

const JointInfo* motor_of(const Solution& s) {
    for (const JointInfo& j : s.joints)
        if (j.kind == "motor") return &j;
    return nullptr;
}

Table::Row row_of(std::vector<Rich> cells, bool emphasis = false) { return {std::move(cells), emphasis}; }

// ---------------------------------------------------------------------------------------------------------
// The sections

Rich subtitle_of(const Solution& s, const ReportInputs& in) {
    Rich r;
    r.text("A " + s.linkage + " balanced by redistributing the mass of its links, after the paper's method (")
        .math(M::row({nu(), M::mo("="), M::mn(input_number(s.nu))}))
        .text(", " + std::to_string(s.states) + " crank angles over one turn). Input: " + in.input_label +
              ". equibal " + in.version + ".");
    return r;
}

std::vector<Rich> highlights_of(const Solution& s) {
    std::vector<Rich> out;
    const std::pair<Rich, const SeriesSummary*> lines[] = {
        {Rich("Peak shaking torque"), &s.summary.torque},
        {Rich("Peak shaking force along ").math(M::mi("x")), &s.summary.force_x},
        {Rich("Peak shaking force along ").math(M::mi("y")), &s.summary.force_y},
    };
    for (const auto& [what, q] : lines) {
        Rich r;
        r.append(what).text(": ");
        if (q->rounding(q->initial.peak) && q->rounding(q->balanced.peak)) {
            r.text("zero to rounding in both designs.");
        } else {
            r.append(value_of(*q, q->initial.peak))
                .text(" \u2192 ")
                .append(value_of(*q, q->balanced.peak))
                .text(" " + unit_text(q->unit) + ", ")
                .append(change_phrase(q->peak_change))
                .text(".");
        }
        out.push_back(std::move(r));
    }
    Rich objective;
    objective.text("Objective (Eq. 8): ")
        .append(significant(s.initial.objective))
        .text(" \u2192 ")
        .append(significant(s.balanced.objective))
        .text(s.optimizer.global.rfind("certified", 0) == 0
                  ? "; the optimum is certified global."
                  : "; the optimum is not certified global (" + s.optimizer.global + ").");
    out.push_back(std::move(objective));
    std::vector<string> no_effect;
    for (const DesignVariable& v : s.design)
        if (v.no_effect) no_effect.push_back(v.name);
    if (!no_effect.empty()) {
        Rich r;
        for (std::size_t i = 0; i < no_effect.size(); ++i) {
            if (i > 0) r.text(i + 1 == no_effect.size() ? " and " : ", ");
            r.math(variable_symbol(no_effect[i]));
        }
        r.text(no_effect.size() == 1 ? " has no effect on the objective and stays at its initial value (Table 2)."
                                     : " have no effect on the objective and stay at their initial values (Table 2).");
        out.push_back(std::move(r));
    }
    return out;
}

Table parameter_table(const Solution& s) {
    Table t;
    t.id = "table-1";
    t.title = "Table 1: the mechanism";
    // The quantities that follow from the inputs, named in the caption: "e, omega and m".
    std::vector<const Parameter*> derived;
    for (const Parameter& p : s.parameters)
        if (p.derived) derived.push_back(&p);
    // A slide line given by a point and a direction (a preset's) has them among the inputs; a planar file's
    // lines run through its points.
    const bool line_directions = std::any_of(s.parameters.begin(), s.parameters.end(),
                                             [](const Parameter& p) { return p.unit == "1" && p.values.size() == 2; });
    t.caption.text("Table 1. The mechanism: lengths, masses, speed").text(line_directions ? " and slide line" : "");
    if (!derived.empty()) {
        t.caption.text(" (the inputs; ");
        for (std::size_t k = 0; k < derived.size(); ++k) {
            if (k > 0) t.caption.text(k + 1 == derived.size() ? " and " : ", ");
            t.caption.math(parameter_symbol(derived[k]->symbol));
        }
        t.caption.text(derived.size() == 1 ? " follows from them)" : " follow from them)");
    }
    t.caption.text(".");
    t.header = {Rich("Symbol"), Rich("Quantity"), Rich("Value"), Rich("Unit")};
    t.align = "llrl";
    for (const Parameter& p : s.parameters) {
        // One number, or a point "(0.3, 0)" set as one number unless a coordinate needs a power of ten.
        Rich value;
        const bool plain = std::none_of(p.values.begin(), p.values.end(),
                                        [](double v) { return input_number(v).find('e') != string::npos; });
        if (p.values.size() == 1) {
            value = input_value(p.values[0]);
        } else if (plain) {
            string point = "(";
            for (std::size_t i = 0; i < p.values.size(); ++i) point += (i ? ", " : "") + input_number(p.values[i]);
            value.number(point + ")");
        } else {
            value.number("(");
            for (std::size_t i = 0; i < p.values.size(); ++i) value.append(input_value(p.values[i])).number(i + 1 < p.values.size() ? ", " : ")");
        }
        t.rows.push_back(row_of({Rich().math(parameter_symbol(p.symbol)), Rich(p.description), std::move(value),
                                 Rich(unit_text(p.unit))}));
    }
    return t;
}

// ---------------------------------------------------------------------------------------------------------
// The kinematic groups (Sec. 3.1 for any linkage), said from Solution::kinematic_groups

// The driven link's name, from the motor's joint.
string driver_of(const Solution& s) {
    const JointInfo* motor = motor_of(s);
    return motor ? motor->to : string();
}

// "the coupler's, the rocker's and the output's" of names.
Rich possessive_list(const std::vector<string>& names) {
    Rich r;
    for (std::size_t i = 0; i < names.size(); ++i) r.text(list_separator(i, names.size()) + "the " + names[i] + "'s");
    return r;
}

// "along its guide fixed to the ground", "along the lever's line (relative to the lever)".
string line_words(const KinematicGroup& g) {
    return g.carrier.empty() ? "along its guide fixed to the ground"
                             : "along the " + g.carrier + "'s line (relative to the " + g.carrier + ")";
}

// One group as a phrase with its formula: "the rocker's angular velocity over omega".
Rich group_phrase(const KinematicGroup& g) {
    Rich r;
    r.text("the " + g.link + "'s ");
    if (g.angular()) {
        r.text(g.acceleration() ? "angular acceleration over " : "angular velocity over ")
            .math(g.acceleration() ? squared(omega()) : omega());
    } else {
        r.text((g.acceleration() ? "acceleration " : "velocity ") + line_words(g) + " over ")
            .math(M::row({M::mi("x"), g.acceleration() ? squared(omega()) : omega()}));
    }
    return r;
}

// The links whose turning the full set has, and the groups of blocks' sliding (their velocity's member).
std::vector<string> turning_links(const Solution& s) {
    std::vector<string> links;
    for (const KinematicGroup& g : s.kinematic_groups)
        if (g.angular() && !g.acceleration()) links.push_back(g.link);
    return links;
}
std::vector<const KinematicGroup*> sliding_blocks(const Solution& s) {
    std::vector<const KinematicGroup*> blocks;
    for (const KinematicGroup& g : s.kinematic_groups)
        if (!g.angular() && !g.acceleration()) blocks.push_back(&g);
    return blocks;
}

// "Pi1 is the slider's velocity ..., Pi2 ... and Pi3 ...", or why a Pi_k is zero.
Rich paper_groups_sentence(const Solution& s) {
    Rich r;
    for (int k = 1; k <= 3; ++k) {
        const string key = "Pi" + std::to_string(k);
        const auto g = std::find_if(s.kinematic_groups.begin(), s.kinematic_groups.end(),
                                    [&](const KinematicGroup& x) { return x.paper == key; });
        r.text(k == 1 ? "" : k == 3 ? " and " : ", ").math(Pi(k)).text(" is ");
        if (g == s.kinematic_groups.end()) r.text("zero");  // no member is it (the coefficients carry 0)
        else r.append(group_phrase(*g));
    }
    return r;
}

// Sec. 3.1's paragraph on the groups of the motion itself.
Rich kinematic_groups_text(const Solution& s) {
    Rich r;
    r.bold("Kinematic groups.").text(" The motion gives further groups, the same for both designs");
    const std::vector<string> turning = turning_links(s);
    const std::vector<const KinematicGroup*> blocks = sliding_blocks(s);
    if (turning.empty() && blocks.empty())
        return r.text(": none here, for the " + driver_of(s) + " turns at ").math(omega()).text(" and no other link moves.");
    r.text(": ");
    if (!turning.empty()) {
        r.text("the angular velocity over ")
            .math(omega())
            .text(" and the angular acceleration over ")
            .math(squared(omega()))
            .text(" of each moving link but the " + driver_of(s) + " (which turns at ")
            .math(omega())
            .text("), here ")
            .append(possessive_list(turning));
        r.text(blocks.empty() ? "" : "; and ");
    }
    if (!blocks.empty()) {
        r.text("the velocity and the acceleration of each slide's block along its line, relative to the line's carrier, over ")
            .math(M::row({M::mi("x"), omega()}))
            .text(" and ")
            .math(M::row({M::mi("x"), squared(omega())}))
            .text(", here ");
        for (std::size_t i = 0; i < blocks.size(); ++i)
            r.text(list_separator(i, blocks.size()) + "the " + blocks[i]->link + "'s " + line_words(*blocks[i]));
    }
    return r.text(". Three of them are the coefficients' ")
        .math(Pi(1))
        .text(", ")
        .math(Pi(2))
        .text(" and ")
        .math(Pi(3))
        .text(": ")
        .append(paper_groups_sentence(s))
        .text(". The figure of the dimensionless coefficients plots them all.");
}

// The caption's "the coupler's and the rocker's turning and the slider's sliding along its guide (Pi1 ...)".
Rich kinematic_groups_caption(const Solution& s) {
    const std::vector<string> turning = turning_links(s);
    const std::vector<const KinematicGroup*> blocks = sliding_blocks(s);
    Rich r;
    if (turning.empty() && blocks.empty()) return r.text("no link (none moves but the " + driver_of(s) + ", at ").math(omega()).text(")");
    if (!turning.empty()) r.append(possessive_list(turning)).text(" turning");
    if (!turning.empty() && !blocks.empty()) r.text(" and ");
    for (std::size_t i = 0; i < blocks.size(); ++i)
        r.text(list_separator(i, blocks.size()) + "the " + blocks[i]->link + "'s sliding " + line_words(*blocks[i]));
    return r.text(" (").append(paper_groups_sentence(s)).text(")");
}

std::vector<Block> method_text(const Solution& s) {
    std::vector<Block> b;
    // Sec. 2: the equimomental triangle.
    b.push_back(paragraph(
        Rich()
            .bold("Equimomental point masses (Sec. 2).")
            .text(" Each designed link is represented by three equal masses ")
            .math(M::row({M::sym("m", "i"), M::mo("/"), M::mn("3")}))
            .text(" at the vertices of an equilateral triangle of circumradius ")
            .math(M::mi("r"))
            .text(" centred on the link's centre of mass. Whatever its orientation, the triangle has the link's "
                  "mass, centre of mass and pseudo-inertia matrix,")));
    b.push_back(equation(M::row({M::over(M::bold("E"), "\u02DC"), M::mo("="), M::mi("m"), M::mo("\u2009"),
                                 M::mi("diag"), M::mo("("), M::frac(squared(M::mi("r")), M::mn("2")), M::mo(","),
                                 M::frac(squared(M::mi("r")), M::mn("2")), M::mo(","), M::mn("1"), M::mo(")")})));
    b.push_back(paragraph(Rich()
                              .text("so ")
                              .math(M::mi("r"))
                              .text(" is the radius of gyration about the axis normal to the plane, and each link's "
                                    "inertia is set by three numbers. The design vector is")));
    std::vector<M> z;
    for (const DesignVariable& v : s.design) z.push_back(variable_symbol(v.name));
    std::vector<M> z_row;
    for (std::size_t i = 0; i < z.size(); ++i) {
        if (i > 0) z_row.push_back(M::mo("\u2009"));
        z_row.push_back(z[i]);
    }
    b.push_back(equation(
        M::row({z_bold(), M::mo("="), M::sup(M::row({M::mo("["), M::row(z_row), M::mo("]")}), M::mi("T"))}), "1"));

    // Sec. 3: natural coordinates.
    std::vector<M> q_row = {M::mo("[")};
    for (std::size_t i = 0; i < s.words.coordinates.size(); ++i) {
        if (i > 0) q_row.push_back(M::mo("\u2009"));
        q_row.push_back(parameter_symbol(s.words.coordinates[i]));
    }
    q_row.push_back(M::mo("]"));
    b.push_back(paragraph(
        Rich()
            .bold("Natural coordinates (Eq. 3\u20134).")
            .text(" The positions ")
            .math(M::row({M::bold("q"), M::mo("="), M::sup(M::row(q_row), M::mi("T"))}))
            .text(" satisfy the constraints ")
            .math(M::row({M::mi("Phi"), M::mo("("), M::bold("q"), M::mo(")"), M::mo("="), M::bold("0")}))
            .text(" (")
            .append(linkage_prose(s.words.constraints))
            .text(" ")
            .math(phi())
            .text("), solved by Newton\u2013Raphson once per crank angle. Differentiating them twice gives the "
                  "accelerations, and with them those of every point mass, which are linear in ")
            .math(ddot(M::bold("q")))
            .text(":")));
    b.push_back(equation(M::row({M::sub(M::mi("Phi"), M::bold("q")), ddot(M::bold("q")), M::mo("="), M::mo("-"),
                                 M::sub(dot(M::mi("Phi")), M::bold("q")), dot(M::bold("q"))}),
                         "4"));

    // Eq. 2 and Davies' method.
    b.push_back(paragraph(Rich()
                              .bold("Inertial screws (Eq. 2).")
                              .text(" By D'Alembert's principle the point masses of link ")
                              .math(M::mi("i"))
                              .text(" put the inertial screw (a torque about the origin and a force)")));
    const M p_k = M::sub(M::bold("p"), M::mi("k"));
    b.push_back(equation(
        M::row({M::subsup(M::mi("$"), M::mi("i"), M::mi("in")), M::mo("="),
                M::column({M::sub(M::mi("tau"), M::mi("i")), M::sub(M::mi("f"), M::row({M::mi("i"), M::mi("x")})),
                           M::sub(M::mi("f"), M::row({M::mi("i"), M::mi("y")}))}),
                M::mo("="), M::mo("-"), M::frac(M::sym("m", "i"), M::mn("3")),
                M::underover(M::mo("sum"), M::row({M::mi("k"), M::mo("="), M::mn("1")}), M::mn("3")),
                M::column({M::row({M::sup(M::row({M::mo("("), M::bold("S"), p_k, M::mo(")")}), M::mi("T")), ddot(p_k)}),
                           ddot(p_k)})}),
        "2"));
    // The network's couplings and unknowns, counted from the description's joints.
    std::vector<string> revolutes, prismatics, motors;
    std::size_t unknowns = 0;
    for (const JointInfo& j : s.joints) {
        (j.kind == "revolute" ? revolutes : j.kind == "prismatic" ? prismatics : motors).push_back(j.name);
        unknowns += j.components.size();
    }
    const string count = std::to_string(unknowns);
    Rich davies;
    davies.bold("Davies' method and the shaking screw (Eq. 5).").text(" The mechanism is a network of couplings: the revolute joint");
    davies.text(revolutes.size() == 1 ? " " : "s ").append(symbol_list(revolutes));
    if (!prismatics.empty()) davies.text(prismatics.size() == 1 ? ", the slide " : ", the slides ").append(symbol_list(prismatics));
    if (!motors.empty()) davies.text(", the motor ").append(symbol_list(motors));
    davies.text(", and each link's inertial screw as a known action. One cut-set around each moving body gives " + count +
                " linear equations for the " + count + " unknown magnitudes (two per revolute joint" +
                (prismatics.empty() ? "" : ", a force and a couple per slide") + ", the motor torque) at every "
                "crank angle. The actions on the ground of the couplings that touch it sum to the shaking screw, the "
                "load the mechanism puts on its base:");
    b.push_back(paragraph(std::move(davies)));
    b.push_back(equation(
        M::row(
            {M::sub(M::mi("$"), M::mi("sh")), M::mo("="), M::column({tau_sh(), M::sub(M::bold("F"), M::mi("sh"))}),
             M::mo("="), M::mo("-"),
             M::underover(M::mo("sum"), M::row({M::mi("i"), M::mo("="), M::mn("1")}), M::sub(M::mi("n"), M::mi("f"))),
             M::column({M::row({M::subsup(M::bold("s"), M::mn("0"), M::mi("i")), M::mo("x"),
                                M::subsup(M::bold("F"), M::mi("i"), M::mo("*"))}),
                        M::subsup(M::bold("F"), M::mi("i"), M::mo("*"))}),
             M::mo("-"),
             M::underover(M::mo("sum"), M::row({M::mi("i"), M::mo("="), M::mn("1")}), M::sub(M::mi("n"), M::mi("t"))),
             M::column({M::subsup(M::mi("tau"), M::mi("i"), M::mo("*")), M::bold("0")})}),
        "5"));

    // Sec. 3.1: the dimensionless coefficients.
    b.push_back(paragraph(
        Rich()
            .bold("Dimensionless coefficients (Sec. 3.1).")
            .text(" The torque and the force have different units, so they are compared through Buckingham's \u03C0 "
                  "theorem, with the total moving mass ")
            .math(M::mi("m"))
            .text(", the " + driver_of(s) + "'s speed ")
            .math(omega())
            .text(" and ")
            .append(linkage_prose(s.words.characteristic_length))
            .text(" ")
            .math(M::row({M::mi("x"), M::mo("="), M::mo("|"), M::mi(s.words.characteristic_points.at(0)),
                          M::mi(s.words.characteristic_points.at(1)), M::mo("|")}))
            .text(" at each state as the repeating variables:")));
    b.push_back(equation(M::row({Pi(4), M::mo("="),
                                 M::frac(M::row({M::mo("|"), M::sub(M::bold("F"), M::mi("sh")), M::mo("|")}),
                                         M::row({M::mi("m"), M::mi("x"), squared(omega())})),
                                 M::text("(force coefficient)")}),
                         "6"));
    b.push_back(equation(
        M::row({Pi(5), M::mo("="), M::frac(tau_sh(), M::row({M::mi("m"), squared(M::mi("x")), squared(omega())})),
                M::text("(torque coefficient)")}),
        "7"));
    b.push_back(paragraph(kinematic_groups_text(s)));

    // Eq. 8 and the nu of this run.
    const string nu_text = input_number(s.nu), one_minus = input_number(1.0 - s.nu);
    b.push_back(paragraph(Rich()
                              .bold("The objective (Eq. 8).")
                              .text(" Over the ")
                              .math(M::row({M::mi("n"), M::mo("="), M::mn(std::to_string(s.states))}))
                              .text(" states of one turn, the optimiser (NLopt, exact gradients) solves")));
    const M sum_j = M::underover(M::mo("sum"), M::row({M::mi("j"), M::mo("="), M::mn("1")}), M::mi("n"));
    b.push_back(equation(M::row({M::under(M::text("minimize"), z_bold()),
                                 M::mi("f"),
                                 M::mo("("),
                                 z_bold(),
                                 M::mo(")"),
                                 M::mo("="),
                                 sum_j,
                                 M::mo("["),
                                 M::mo("("),
                                 M::mn("1"),
                                 M::mo("-"),
                                 nu(),
                                 M::mo(")"),
                                 squared(Pi(4)),
                                 M::mo("+"),
                                 nu(),
                                 squared(Pi(5)),
                                 M::mo("]"),
                                 M::text("subject to"),
                                 M::under(z_bold(), M::mo("_")),
                                 M::mo("<="),
                                 z_bold(),
                                 M::mo("<="),
                                 M::over(z_bold(), "\u00AF")}),
                         "8"));
    b.push_back(paragraph(Rich()
                              .text("where ")
                              .math(M::row({nu(), M::mo("="), M::mn("0")}))
                              .text(" balances the shaking force alone and ")
                              .math(M::row({nu(), M::mo("="), M::mn("1")}))
                              .text(" the shaking moment alone. This run uses ")
                              .math(M::row({nu(), M::mo("="), M::mn(nu_text)}))
                              .text(":")));
    b.push_back(
        equation(M::row({M::mi("f"), M::mo("("), z_bold(), M::mo(")"), M::mo("="), sum_j, M::mo("["), M::mn(one_minus),
                         squared(Pi(4)), M::mo("+"), M::mn(nu_text), squared(Pi(5)), M::mo("]")})));
    b.push_back(paragraph(
        Rich()
            .text("The shaking screw is linear in each link's inertial parameters ")
            .math(M::row({M::mi("m"), M::sym("x", kCentreOfMass), M::mo(","), M::mi("m"), M::sym("y", kCentreOfMass),
                          M::mo(","), M::mi("m"), M::mo("("), squared(M::mi("r")), M::mo("+"),
                          squared(M::sym("x", kCentreOfMass)), M::mo("+"), squared(M::sym("y", kCentreOfMass)),
                          M::mo(")")}))
            .text(", so the sum collapses once to a small quadratic form; a variable whose row of that form is zero "
                  "has no effect and is reported as such instead of being given an arbitrary value.")));
    return b;
}

// Why a variable has no effect, in terms the reader can check: the cases that occur for any linkage whose
// driver turns at constant speed (its radius; its centre of mass about a pivot at the origin when only the
// moment counts; any radius when only the force counts), and the general statement otherwise.
Rich no_effect_reason(const Solution& s, const DesignVariable& v) {
    const JointInfo* motor = motor_of(s);
    const bool driven = motor != nullptr && motor->to == v.link;
    const bool radius = v.quantity == DesignVariable::Quantity::Radius;
    const bool centre = !radius;
    bool pivot_at_origin = false;
    if (driven) {
        const int l = s.link_index(v.link);
        const NamedPoint& first = s.point(s.links[static_cast<std::size_t>(l)].joints.front());
        pivot_at_origin = first.fixed && first.positions.front().norm() < 1e-12;
    }
    Rich r;
    r.math(variable_symbol(v.name)).text(" has no effect: ");
    if (radius && driven) {
        r.text("the " + v.link +
               " turns at constant speed, so its angular acceleration is zero and its moment of "
               "inertia about its centre of mass, ")
            .math(M::row({M::mi("m"), squared(M::mi("r"))}))
            .text(", enters no load (in Eq. 2 the radius only adds ")
            .math(M::row({M::mi("m"), squared(M::mi("r")), M::mi("alpha")}))
            .text(" to the torque). It stays at its initial value; any value in its bounds is as good.");
    } else if (radius && s.nu == 0.0) {
        r.text("with ")
            .math(M::row({nu(), M::mo("="), M::mn("0")}))
            .text(
                " only the shaking force counts, and a moment of inertia changes no force. It stays at its initial "
                "value.");
    } else if (centre && driven && s.nu == 1.0 && pivot_at_origin) {
        r.text("with ")
            .math(M::row({nu(), M::mo("="), M::mn("1")}))
            .text(" only the shaking moment about the origin counts; the " + v.link +
                  "'s centre of mass turns about its pivot at the origin at constant speed, so its inertial force "
                  "passes through the origin and has no moment about it. It stays at its initial value.");
    } else {
        r.text(
            "Eq. 8 does not change with it (its row of the collapsed quadratic form is zero). It stays at its "
            "initial value.");
    }
    return r;
}

Table design_table(const Solution& s, bool paper_case) {
    const PaperReported paper;
    Table t;
    t.id = "table-2";
    t.title = "Table 2: design variables";
    t.caption.text("Table 2. Design variables: bounds, initial guess ")
        .math(M::sub(z_bold(), M::mn("0")))
        .text(" and optimum")
        .text(paper_case ? ", beside the paper's optimum (its Table 2)." : ".");
    t.header = {Rich("Variable"), Rich().math(M::under(z_bold(), M::mo("_"))), Rich().math(M::over(z_bold(), "\u00AF")),
                Rich().math(M::sub(z_bold(), M::mn("0"))), Rich("Optimum")};
    t.align = "lrrrr";
    if (paper_case) {
        t.header.push_back(Rich("Paper"));
        t.align += "r";
    }
    t.header.push_back(Rich("Unit"));
    t.align += "l";
    const std::vector<double>& z0 = s.initial.z;
    const std::vector<double>& z = s.balanced.z;
    bool rounding = false;
    for (std::size_t i = 0; i < s.design.size(); ++i) {
        const DesignVariable& v = s.design[i];
        // A value within rounding of zero (the solver's, 1e-16 m) as "≈ 0": its digits say nothing.
        auto value = [&](double x) {
            if (x == 0.0 || std::abs(x) > kRoundingFraction * (v.upper - v.lower)) return significant(x, kDesignDigits);
            rounding = true;
            return approx_zero();
        };
        Rich optimum = value(z[i]);
        if (v.no_effect) optimum.text("\u2009*");
        std::vector<Rich> cells = {Rich().math(variable_symbol(v.name)), value(v.lower), value(v.upper), value(z0[i]), optimum};
        if (paper_case)
            cells.push_back(i < paper.optimum.size() ? significant(std::stod(string(paper.optimum[i])), kDesignDigits) : Rich());
        cells.push_back(bracket_unit(v.unit));
        t.rows.push_back(row_of(std::move(cells), v.no_effect));
    }
    // What the variables are, once per link.
    for (const Link& link : s.links) {
        if (link.design_block < 0) continue;
        std::vector<const DesignVariable*> vars;
        for (const DesignVariable& v : s.design)
            if (v.link == link.name) vars.push_back(&v);
        if (vars.empty()) continue;
        Rich note;
        for (std::size_t k = 0; k < vars.size(); ++k) {
            if (k > 0) note.text(k + 1 == vars.size() ? " and " : ", ");
            note.math(variable_symbol(vars[k]->name));
        }
        note.text(": the " + link.name + "'s radius of gyration and centre of mass, in its frame (x from " +
                  link.joints.front() + " to " + link.joints.back() + ").");
        t.notes.push_back(std::move(note));
    }
    for (const DesignVariable& v : s.design)
        if (v.no_effect) t.notes.push_back(Rich("* ").append(no_effect_reason(s, v)));
    if (rounding)
        t.notes.push_back(Rich()
                              .append(approx_zero())
                              .text(": zero to rounding, at most ")
                              .math(M::sup(M::mn("10"), M::mn("\u22129")))
                              .text(" of the variable's range from zero."));
    if (s.optimizer.flat_directions > 0)
        t.notes.push_back(Rich("Not unique: the objective is flat along " +
                               std::to_string(s.optimizer.flat_directions) +
                               " direction(s) of the variables inside their bounds, so this optimum is one of a "
                               "family of equally good designs."));
    if (paper_case)
        t.notes.push_back(
            Rich("The paper's optimum is where its interior-point method stopped; where a variable has no "
                 "effect, any value is optimal, and the others agree to the solvers' tolerances."));
    return t;
}

Table shaking_table(const Solution& s, bool paper_case) {
    const PaperReported paper;
    Table t;
    t.id = "table-3";
    t.title = "Table 3: shaking torque and force";
    t.caption
        .text(
            "Table 3. The shaking screw (Eq. 5): peak (largest absolute value over the turn) and RMS (over one "
            "turn, each pose once), initial and balanced, and their changes")
        .text(paper_case ? ", beside the reductions the paper reports (Sec. 4), as changes." : ".");
    t.header = {Rich("Quantity"), Rich("Peak, initial"), Rich("Peak, balanced"), Rich("Change")};
    t.align = "lrrr";
    if (paper_case) {
        t.header.push_back(Rich("Paper"));
        t.align += "r";
    }
    for (const char* h : {"RMS, initial", "RMS, balanced", "Change"}) t.header.push_back(Rich(h));
    t.align += "rrr";
    struct Q {
        Rich name;
        const SeriesSummary& summary;
        std::string_view paper;  // the reduction the paper prints [%]
    };
    const Q rows[] = {
        {Rich("Torque ").math(tau_sh()), s.summary.torque, paper.torque_reduction},
        {Rich("Force ").math(F_sh("x")), s.summary.force_x, paper.force_x_reduction},
        {Rich("Force ").math(F_sh("y")), s.summary.force_y, paper.force_y_reduction},
    };
    for (const Q& q : rows) {
        const SeriesSummary& v = q.summary;
        std::vector<Rich> cells = {Rich(q.name).text(" ").append(bracket_unit(v.unit)), value_of(v, v.initial.peak),
                                   value_of(v, v.balanced.peak), change_cell(v.peak_change)};
        if (paper_case) cells.push_back(Rich().number(string(kMinus) + string(q.paper) + "\u2009%"));
        cells.push_back(value_of(v, v.initial.rms));
        cells.push_back(value_of(v, v.balanced.rms));
        cells.push_back(change_cell(v.rms_change));
        t.rows.push_back(row_of(std::move(cells)));
    }
    t.notes.push_back(rounding_rule_note());
    return t;
}

// "the force along x", set as text with the axis as a formula.
Rich force_along(const char* axis) { return Rich("the force along ").math(M::mi(axis)); }

// What shaking force remains: the component with the larger balanced peak, in newtons (what a reader
// feels), with its share of its initial peak. Along the slide, that is the reciprocating mass, which
// moving mass within the links cannot cancel.
Rich remaining_force(const Solution& s) {
    const SeriesSummary &x = s.summary.force_x, &y = s.summary.force_y;
    if (x.rounding(x.balanced.peak) && y.rounding(y.balanced.peak))
        return Rich("No shaking force is left: both its components are zero to rounding in the balanced design.");
    const bool along_x = x.balanced.peak >= y.balanced.peak;
    const SeriesSummary& q = along_x ? x : y;
    // A block on a guide fixed to the ground along that axis: its mass reciprocates with it.
    const Guide* along_slide = nullptr;
    for (const Guide& g : s.guides)
        if (along_slide == nullptr && g.fixed() &&
            (along_x ? std::abs(g.direction.x()) >= std::abs(g.direction.y()) : std::abs(g.direction.y()) > std::abs(g.direction.x())))
            along_slide = &g;
    Rich r;
    r.text("The larger part of the shaking force left is ")
        .append(force_along(along_x ? "x" : "y"))
        .text(", with a peak of ")
        .append(value_of(q, q.balanced.peak, 4))
        .text(" N");
    if (q.rounding(q.initial.peak)) {
        r.text(", where the initial design had none");
    } else {
        const double kept = 100.0 * q.balanced.peak / q.initial.peak;
        r.text(" (").number(unsigned_percent(kept)).text(" of its initial peak");
        r.text(q.peak_change.trend == Trend::Rise ? ": balancing for this " : ")");
        if (q.peak_change.trend == Trend::Rise) r.math(nu()).text(" raised it)");
    }
    if (along_slide != nullptr && q.peak_change.trend != Trend::Rise)
        r.text(", along the " + along_slide->link + "'s guide: redistributing mass within the links can move their "
               "centres of mass but not the mass that reciprocates with the " + along_slide->link + ".");
    else
        r.text(".");
    return r;
}

std::vector<Block> shaking_text(const Solution& s, bool paper_case) {
    std::vector<Block> b;
    Rich r;
    r.text("The objective of Eq. 8 falls from ")
        .append(significant(s.initial.objective))
        .text(" at ")
        .math(M::sub(z_bold(), M::mn("0")))
        .text(" to ")
        .append(significant(s.balanced.objective))
        .text(" at the optimum. RMS values are over one turn, each pose once: of the " + std::to_string(s.states) +
              " states from 0\u00B0 to 360\u00B0, the last, the same pose as the first, is left out.");
    b.push_back(paragraph(std::move(r)));
    b.push_back(paragraph(remaining_force(s)));
    if (paper_case) {
        Rich p;
        p.text("The paper reports reductions of 99.99, 65.93 and 98.7 % for its case (Sec. 4); this run's peaks are ")
            .append(change_phrase(s.summary.torque.peak_change))
            .text(", ")
            .append(change_phrase(s.summary.force_x.peak_change))
            .text(" and ")
            .append(change_phrase(s.summary.force_y.peak_change))
            .text(".");
        b.push_back(paragraph(std::move(p)));
    }
    return b;
}

// ---------------------------------------------------------------------------------------------------------
// Figures and what to look for in them

FigureItem fig3_item(const Solution& s) {
    Rich c;
    c.text("Fig. 3. Shaking torque (a) and the ")
        .math(M::mi("x"))
        .text(" (b) and ")
        .math(M::mi("y"))
        .text(
            " (c) components of the shaking force over one turn, initial design dashed, balanced solid, as in "
            "the paper's Fig. 3. Look for how far each solid curve lies inside its dashed one: the peaks are ")
        .append(change_phrase(s.summary.torque.peak_change))
        .text(" (a), ")
        .append(change_phrase(s.summary.force_x.peak_change))
        .text(" (b) and ")
        .append(change_phrase(s.summary.force_y.peak_change))
        .text(" (c).");
    return {"fig3", std::move(c)};
}

// What panel (b) of the coefficients shows: flat at zero where the balanced moment is rounding, else the
// moment left.
Rich torque_coefficient_note(const Solution& s) {
    const SeriesSummary& t = s.summary.torque;
    if (t.rounding(t.balanced.peak)) return Rich("(b) is flat at zero: the balanced design cancels the shaking moment.");
    return Rich("(b) is not flat: the balanced design leaves a shaking moment, its peak ").append(change_phrase(t.peak_change)).text(".");
}

std::vector<FigureItem> other_figure_items(const Solution& s) {
    std::vector<FigureItem> out;
    const bool x_dominates = s.summary.force_x.balanced.peak >= s.summary.force_y.balanced.peak;
    out.push_back(
        {"shaking_force_polar",
         Rich()
             .text("The shaking force vector over one turn, drawn from the origin (equal scales; a marker at ")
             .math(M::row({phi(), M::mo("="), M::mn("0")}))
             .text(", an arrow for the sense). Look for the balanced loop's size and shape: it is flattened "
                   "along ")
             .math(M::mi(x_dominates ? "x" : "y"))
             .text(", the direction in which force remains.")});
    out.push_back({"centre_of_mass",
                   Rich()
                       .text("The path of the whole mechanism's centre of mass over one turn, over the linkage at ")
                       .math(M::row({phi(), M::mo("="), M::mn("60"), M::mo("\u00B0")}))
                       .text(". Force balance is keeping this point still (the total mass times its acceleration is "
                             "minus the shaking force): look for how much shorter the balanced path is.")});
    out.push_back({"coefficients",
                   Rich()
                       .text("(a) ")
                       .math(Pi(4))
                       .text(" and (b) ")
                       .math(Pi(5))
                       .text(" of both designs at every state, whose squares Eq. 8 sums; (c) the velocity and (d) the "
                             "acceleration groups of ")
                       .append(kinematic_groups_caption(s))
                       .text(", the same for both designs. ")
                       .append(torque_coefficient_note(s))});
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// The force-moment trade-off

bool same_value(double a, double b, double scale) { return std::abs(a - b) <= 1e-6 * scale + 1e-12; }

// One optimum of the trade-off as the text compares them: the swept ones and, when its nu is not among
// them, this run's own.
struct TradeOffPoint {
    double nu, rms4, rms5;
};

// "ν = 0.3", "ν = 0.3 and 0.5", "ν = 0.3, 0.4 and 0.5", or "ν = 0.3 to 0.9" for a run of neighbours.
Rich nu_values(const std::vector<double>& values, bool neighbours) {
    Rich r;
    r.math(M::row({nu(), M::mo("="), M::mn(input_number(values.front()))}));
    if (values.size() > 2 && neighbours) return r.text(" to ").math(M::mn(input_number(values.back())));
    for (std::size_t i = 1; i < values.size(); ++i)
        r.text(i + 1 == values.size() ? " and " : ", ").math(M::mn(input_number(values[i])));
    return r;
}

std::vector<Block> pareto_text(const Solution& s, const std::vector<ParetoPoint>& front) {
    std::vector<Block> b;
    if (front.empty()) return b;
    const ParetoPoint* chosen = nullptr;
    std::vector<TradeOffPoint> points;
    for (const ParetoPoint& p : front) {
        points.push_back({p.nu, p.rms_force_coefficient, p.rms_torque_coefficient});
        if (std::abs(p.nu - s.nu) < 1e-12) chosen = &p;
    }
    if (chosen == nullptr) points.push_back({s.nu, s.balanced.rms_force_coefficient, s.balanced.rms_torque_coefficient});
    std::sort(points.begin(), points.end(), [](const TradeOffPoint& a, const TradeOffPoint& c) { return a.nu < c.nu; });
    double best4 = std::numeric_limits<double>::infinity(), best5 = best4, worst4 = 0.0, worst5 = 0.0;
    for (const TradeOffPoint& p : points) {
        best4 = std::min(best4, p.rms4);
        best5 = std::min(best5, p.rms5);
        worst4 = std::max(worst4, p.rms4);
        worst5 = std::max(worst5, p.rms5);
    }
    const double scale4 = std::max(worst4, 1e-300), scale5 = std::max(worst5, 1e-300);
    auto value = [](double v, double scale) {
        return v <= kRoundingFraction * scale ? Rich("0 (to rounding)") : significant(v, 4);
    };
    // The optima that reach both least RMS coefficients at once (the utopia point), and whether they are
    // neighbours in nu.
    std::vector<double> ideal;
    std::size_t first_ideal = points.size(), last_ideal = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (same_value(points[i].rms4, best4, scale4) && same_value(points[i].rms5, best5, scale5)) {
            ideal.push_back(points[i].nu);
            first_ideal = std::min(first_ideal, i);
            last_ideal = i;
        }
    const bool neighbours = !ideal.empty() && last_ideal - first_ideal + 1 == ideal.size();
    const bool this_run_ideal = same_value(s.balanced.rms_force_coefficient, best4, scale4) &&
                                same_value(s.balanced.rms_torque_coefficient, best5, scale5);
    Rich intro;
    intro.text("Each point is the optimum for one ")
        .math(nu())
        .text(" of " + std::to_string(front.size()) + " from 0 to 1 (")
        .italic("equibal sweep")
        .text("), placed by the RMS over the states of Eq. 8 of its force coefficient ")
        .math(Pi(4))
        .text(" and torque coefficient ")
        .math(Pi(5))
        .text(". Optima that coincide to the printed digits are labelled together; this run's ")
        .math(nu())
        .text(chosen != nullptr ? " is ringed." : ", not one of them, is drawn as a point of its own.");
    b.push_back(paragraph(std::move(intro)));
    Rich what;
    if (!ideal.empty()) {
        what.text("For ")
            .append(nu_values(ideal, neighbours))
            .text(" the optimum reaches the least RMS ")
            .math(Pi(4))
            .text(" (")
            .append(value(best4, scale4))
            .text(") and the least RMS ")
            .math(Pi(5))
            .text(" (")
            .append(value(best5, scale5))
            .text(") of all these optima at once: there force and moment balancing do not compete")
            .text(neighbours && ideal.size() > 1 ? ", so the choice of " : ". ");
        if (neighbours && ideal.size() > 1) what.math(nu()).text(" within that range does not matter. ");
    } else {
        what.text("No optimum reaches both least coefficients at once: lowering RMS ")
            .math(Pi(5))
            .text(" from ")
            .append(value(worst5, scale5))
            .text(" to ")
            .append(value(best5, scale5))
            .text(" costs RMS ")
            .math(Pi(4))
            .text(" a rise from ")
            .append(value(best4, scale4))
            .text(" to ")
            .append(value(worst4, scale4))
            .text(", and ")
            .math(nu())
            .text(" chooses where on that curve the design sits. ");
    }
    const ParetoPoint& first = front.front();
    const ParetoPoint& last = front.back();
    if (first.nu == 0.0 && last.nu == 1.0) {
        what.text("At the ends, ")
            .math(M::row({nu(), M::mo("="), M::mn("0")}))
            .text(" ignores the moment (RMS ")
            .math(Pi(5))
            .text(" ")
            .append(value(first.rms_torque_coefficient, scale5))
            .text(") and ")
            .math(M::row({nu(), M::mo("="), M::mn("1")}))
            .text(" ignores the force (RMS ")
            .math(Pi(4))
            .text(" ")
            .append(value(last.rms_force_coefficient, scale4))
            .text(").");
    }
    b.push_back(paragraph(std::move(what)));
    // Where this run's nu sits.
    Rich here;
    here.text("This run's ")
        .math(M::row({nu(), M::mo("="), M::mn(input_number(s.nu))}))
        .text(" gives RMS ")
        .math(Pi(4))
        .text(" ")
        .append(value(s.balanced.rms_force_coefficient, scale4))
        .text(" and RMS ")
        .math(Pi(5))
        .text(" ")
        .append(value(s.balanced.rms_torque_coefficient, scale5));
    if (this_run_ideal) {
        here.text(": nothing is given up in either coefficient.");
    } else {
        here.text(": ")
            .append(value(s.balanced.rms_force_coefficient - best4, scale4))
            .text(" above the least RMS ")
            .math(Pi(4))
            .text(" and ")
            .append(value(s.balanced.rms_torque_coefficient - best5, scale5))
            .text(" above the least RMS ")
            .math(Pi(5))
            .text(" of these optima.");
    }
    b.push_back(paragraph(std::move(here)));
    return b;
}

Table pareto_table(const Solution& s, const std::vector<ParetoPoint>& front) {
    Table t;
    t.id = "table-4";
    t.title = "Table 4: the optima over \u03BD";
    t.caption.text("Table 4. The optima of the sweep over ")
        .math(nu())
        .text(" (pareto.csv): objective, RMS coefficients and the changes of the peaks; this run's ")
        .math(nu())
        .text(" marked.");
    t.header = {Rich().math(nu()),     Rich().math(M::mi("f")), Rich("RMS ").math(Pi(4)), Rich("RMS ").math(Pi(5)),
                Rich().math(tau_sh()), Rich().math(F_sh("x")),  Rich().math(F_sh("y"))};
    t.align = "rrrrrrr";
    double most_f = 0.0, most4 = 0.0, most5 = 0.0;
    for (const ParetoPoint& p : front) {
        most_f = std::max(most_f, p.objective);
        most4 = std::max(most4, p.rms_force_coefficient);
        most5 = std::max(most5, p.rms_torque_coefficient);
    }
    for (const ParetoPoint& p : front) {
        t.rows.push_back(
            row_of({Rich().number(input_number(p.nu)), value_or_zero(p.objective, most_f),
                    value_or_zero(p.rms_force_coefficient, most4), value_or_zero(p.rms_torque_coefficient, most5),
                    change_cell(p.torque_change), change_cell(p.force_x_change), change_cell(p.force_y_change)},
                   std::abs(p.nu - s.nu) < 1e-12));
    }
    t.notes.push_back(Rich("The last three columns are the changes of the peak shaking torque and force from ")
                          .math(M::sub(z_bold(), M::mn("0")))
                          .text(" to each optimum, by the rules of Table 3. In the other columns, ")
                          .append(approx_zero())
                          .text(" is zero to rounding, at most ")
                          .math(M::sup(M::mn("10"), M::mn("\u22129")))
                          .text(" of the column's largest value."));
    return t;
}

// ---------------------------------------------------------------------------------------------------------
// What balancing costs the bearings and the motor

Table loads_table(const Solution& s) {
    Table t;
    t.id = "table-5";
    t.title = "Table 5: joint loads and motor torque";
    t.caption.text(
        "Table 5. Joint loads and motor torque: peak and RMS (over one turn, each pose once), initial and "
        "balanced, and their changes (the force's magnitude at a joint, the torque of the motor).");
    t.header = {Rich("Joint"),        Rich("Acts"),          Rich("Peak, initial"), Rich("Peak, balanced"), Rich("Change"),
                Rich("RMS, initial"), Rich("RMS, balanced"), Rich("Change"),        Rich("Unit")};
    t.align = "llrrrrrrl";
    for (std::size_t k = 0; k < s.joints.size(); ++k) {
        const JointInfo& j = s.joints[k];
        const SeriesSummary& q = s.summary.joints[k];
        Rich name = Rich().math(M::named(j.name));
        name.text(j.kind == "motor" ? " (motor)" : j.kind == "prismatic" ? " (slide)" : "");
        t.rows.push_back(row_of({name, Rich(j.from + " on " + j.to), value_of(q, q.initial.peak),
                                 value_of(q, q.balanced.peak), change_cell(q.peak_change), value_of(q, q.initial.rms),
                                 value_of(q, q.balanced.rms), change_cell(q.rms_change),
                                 Rich().number(unit_text(q.unit))}));
    }
    const auto slides = std::count_if(s.joints.begin(), s.joints.end(), [](const JointInfo& j) { return j.kind == "prismatic"; });
    t.notes.push_back(Rich(slides == 1 ? "Each load is the action of the first body on the second; the slide's couple is left "
                                         "out (its force is normal to the slide). Changes and "
                           : slides > 1 ? "Each load is the action of the first body on the second; the slides' couples are "
                                          "left out (each force is normal to its slide). Changes and "
                                        : "Each load is the action of the first body on the second. Changes and ")
                          .append(approx_zero())
                          .text(" as in Table 3."));
    return t;
}

// "O (ground on crank, −65.93 %)": a joint and its change, for the sentences.
Rich joint_change(const JointInfo& j, const Change& c) {
    return Rich().math(M::named(j.name)).text(" (" + j.from + " on " + j.to + ", ").append(change_cell(c)).text(")");
}

// "A, B and C" of joint changes.
Rich joint_list(const Solution& s, const std::vector<std::size_t>& joints, bool rms = false) {
    Rich r;
    for (std::size_t i = 0; i < joints.size(); ++i) {
        if (i > 0) r.text(i + 1 == joints.size() ? " and " : ", ");
        const SeriesSummary& q = s.summary.joints[joints[i]];
        r.append(joint_change(s.joints[joints[i]], rms ? q.rms_change : q.peak_change));
    }
    return r;
}

// The joints (not the motor) whose peak, or RMS, has trend `t`, largest change first.
std::vector<std::size_t> joints_with(const Solution& s, Trend t, bool rms = false) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < s.joints.size(); ++k) {
        const Change& c = rms ? s.summary.joints[k].rms_change : s.summary.joints[k].peak_change;
        if (s.joints[k].kind != "motor" && c.trend == t) out.push_back(k);
    }
    // A rise from zero (NaN) counts as the largest rise.
    auto size = [&](std::size_t k) {
        const Change& c = rms ? s.summary.joints[k].rms_change : s.summary.joints[k].peak_change;
        return std::isnan(c.percent) ? std::numeric_limits<double>::infinity() : std::abs(c.percent);
    };
    if (t != Trend::Unchanged)  // unchanged ones stay in the joints' order
        std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) { return size(a) > size(b); });
    return out;
}

std::vector<Block> loads_text(const Solution& s) {
    std::vector<Block> b;
    const std::vector<std::size_t> rises = joints_with(s, Trend::Rise), falls = joints_with(s, Trend::Fall),
                                   same = joints_with(s, Trend::Unchanged);
    std::vector<Rich> sentences = {Rich("Balancing moves mass, and the bearings carry the inertia of the moved mass.")};
    if (!rises.empty())
        sentences.push_back(Rich("The peak load rises at ")
                                .append(joint_list(s, rises))
                                .text(rises.size() > 1 ? ", largest first." : "."));
    else
        sentences.push_back(Rich("No joint's peak load rises."));
    if (falls.size() == 1)
        sentences.push_back(Rich("It falls at ").append(joint_list(s, falls)).text("."));
    else if (falls.size() > 1)
        sentences.push_back(Rich("It falls most at ")
                                .append(joint_list(s, {falls.front()}))
                                .text(" and least at ")
                                .append(joint_list(s, {falls.back()}))
                                .text("."));
    if (!same.empty()) {
        Rich r(same.size() == 1 ? "The peak at " : "The peaks at ");
        for (std::size_t i = 0; i < same.size(); ++i)
            r.text(list_separator(i, same.size())).math(M::named(s.joints[same[i]].name));
        sentences.push_back(r.text(same.size() == 1 ? " is unchanged." : " are unchanged."));
    }
    if (!rises.empty()) sentences.push_back(Rich("Bearings are rated for the balanced peaks of Table 5, not the initial ones."));
    // A peak can fall while the load's RMS rises: the bearing's wear follows the RMS.
    std::vector<std::size_t> rms_rises;
    for (std::size_t k : joints_with(s, Trend::Rise, true))
        if (s.summary.joints[k].peak_change.trend != Trend::Rise) rms_rises.push_back(k);
    if (!rms_rises.empty())
        sentences.push_back(Rich("The RMS load, which the bearing's wear follows, rises where the peak does not: at ")
                                .append(joint_list(s, rms_rises, true))
                                .text("."));
    Rich r;
    for (std::size_t i = 0; i < sentences.size(); ++i) r.text(i == 0 ? "" : " ").append(sentences[i]);
    b.push_back(paragraph(std::move(r)));
    const JointInfo* motor = motor_of(s);
    if (motor != nullptr) {
        const SeriesSummary& q = s.summary.motor_torque;
        Rich m;
        if (q.rounding(q.initial.peak) && q.rounding(q.balanced.peak)) {
            m.text("The motor's torque is zero to rounding in both designs: at these states the links need none.");
            b.push_back(paragraph(std::move(m)));
            return b;
        }
        m.text("The motor's peak torque goes from ")
            .append(value_of(q, q.initial.peak, 4))
            .text(" to ")
            .append(value_of(q, q.balanced.peak, 4))
            .text(" N\u2009m (")
            .append(change_cell(q.peak_change))
            .text("), its RMS from ")
            .append(value_of(q, q.initial.rms, 4))
            .text(" to ")
            .append(value_of(q, q.balanced.rms, 4))
            .text(" N\u2009m (")
            .append(change_cell(q.rms_change))
            .text("). The largest power it delivers, the largest ")
            .math(M::row({M::sub(M::mi("tau"), M::mi("m")), omega()}))
            .text(" at ")
            .math(M::row({omega(), M::mo("="), M::mn(fixed(s.omega, 2))}))
            .text(" rad/s, goes from ")
            .append(value_or_zero(s.summary.peak_power_initial, q.scale * s.omega, 4))
            .text(" to ")
            .append(value_or_zero(s.summary.peak_power_balanced, q.scale * s.omega, 4))
            .text(
                " W. With no friction and no external load, its mean power over a turn is zero either way: the "
                "torque only exchanges kinetic energy with the links.");
        b.push_back(paragraph(std::move(m)));
    }
    return b;
}

// ---------------------------------------------------------------------------------------------------------
// The optimiser's record

Table optimizer_table(const Solution& s) {
    const OptimizerReport& o = s.optimizer;
    Table t;
    t.id = "table-6";
    t.title = "Table 6: the optimiser's record";
    t.caption.text("Table 6. The optimiser's record.");
    t.header = {Rich("Item"), Rich("Value")};
    t.align = "ll";
    t.rows.push_back(row_of({Rich("Algorithm"), Rich(o.algorithm)}));
    t.rows.push_back(row_of({Rich("Status"), Rich(o.status)}));
    t.rows.push_back(row_of({Rich("Local runs"), Rich().number(std::to_string(o.starts))}));
    t.rows.push_back(
        row_of({Rich("Evaluations (objective and gradient)"), Rich().number(std::to_string(o.evaluations))}));
    t.rows.push_back(row_of({Rich("Time"), Rich().number(fmt::format("{:.3f}", o.seconds * 1e3) + "\u2009ms")}));
    t.rows.push_back(row_of({Rich("Objective at the optimum"), significant(o.objective, 9)}));
    // As the certificate below writes its numbers (three digits, e-notation), so that the two read alike.
    t.rows.push_back(
        row_of({Rich("Projected gradient norm"), Rich().number(minus_sign(fmt::format("{:.3g}", o.projected_gradient_norm)))}));
    t.rows.push_back(row_of({Rich("Global optimum"), Rich(o.global)}));
    t.rows.push_back(row_of(
        {Rich("Flat directions"), Rich(o.flat_directions == 0 ? string("none: the optimum is unique")
                                                              : std::to_string(o.flat_directions) +
                                                                    ": one of a family of equally good designs")}));
    return t;
}

}  // namespace

Rich significant(double value, int digits) {
    const SignificantParts p = significant_parts(value, digits);
    if (p.exponent == 0) return Rich().number(p.mantissa);
    return power_of_ten(p.mantissa, p.exponent);
}

Rich joint_loads_caption(const Solution& s) {
    std::vector<string> revolutes, prismatics;
    for (const JointInfo& j : s.joints)
        if (j.kind == "revolute") revolutes.push_back(j.name);
        else if (j.kind == "prismatic") prismatics.push_back(j.name);
    Rich r("The force magnitude at the joint");
    r.text(revolutes.size() == 1 ? " " : "s ").append(symbol_list(revolutes));
    if (!prismatics.empty()) r.text(prismatics.size() == 1 ? " and on the slide " : " and on the slides ").append(symbol_list(prismatics));
    return r.text(" over one turn, with each peak's change. Look for the joints whose balanced curve lies above the "
                  "initial one.");
}

Report build_report(const ReportInputs& in) {
    const Solution& s = *in.solution;
    const std::vector<ParetoPoint> no_front;
    const std::vector<ParetoPoint>& front = in.front != nullptr ? *in.front : no_front;
    Report r;
    r.name = s.name;
    r.linkage = s.linkage;
    r.version = in.version;
    r.subtitle = subtitle_of(s, in);
    r.highlights = highlights_of(s);

    r.mechanism = {"mechanism", "The mechanism", {}};
    // The point masses drawn: three per designed link, and one at each block that has a mass.
    std::vector<string> point_blocks;
    bool all_designed = true;
    for (const Link& link : s.links) {
        all_designed = all_designed && link.design_block >= 0;
        if (link.design_block < 0 && link.mass > 0.0) point_blocks.push_back(link.name);
    }
    Rich masses = linkage_prose(s.words.description)
                      .text(" Table 1 lists the inputs; the drawing shows the linkage with the point masses of both "
                            "designs, three per ")
                      .text(all_designed ? "link (Sec. 2)." : point_blocks.empty() ? "designed link (Sec. 2)." : "designed link (Sec. 2), and ");
    if (!point_blocks.empty())
        masses.append(possessive_list(point_blocks)).text(point_blocks.size() == 1 ? " mass at its point." : " masses at their points.");
    r.mechanism.text.push_back(paragraph(std::move(masses)));
    r.parameters = parameter_table(s);
    r.mechanism_figure = {"mechanism",
                          Rich()
                              .text("The linkage at ")
                              .math(M::row({phi(), M::mo("="), M::mn("60"), M::mo("\u00B0")}))
                              .text(" with the equimomental triangles of the initial (dashed) and balanced (solid) "
                                    "designs; disc areas are proportional to mass. Look for where the balanced design "
                                    "puts the links' centres of mass.")};

    r.method = {"method", "The method in brief", method_text(s)};

    r.design = {"design", "Design variables (Table 2)", {}};
    // The counts from the description: six variables and two links for a slider-crank, nine and three for a
    // four-bar.
    std::size_t designed_links = 0;
    for (const Link& link : s.links) designed_links += link.design_block >= 0 ? 1 : 0;
    r.design.text.push_back(paragraph(
        Rich().text("The " + count_in_words(s.design.size()) + " variables of Eq. 1 set the " +
                    (designed_links == 1 ? string("one link's") : count_in_words(designed_links) + " links'") +
                    " inertia; their bounds and initial guess are the inputs, in the form of the paper's "
                    "Table 2. The optimiser (its record is Table 6) moves only the variables that have an effect.")));
    r.design_table = design_table(s, in.paper_case);

    r.shaking = {"shaking", "Shaking torque and force", shaking_text(s, in.paper_case)};
    r.shaking_table = shaking_table(s, in.paper_case);

    r.figures = {"figures", "Figures", {}};
    r.fig3 = fig3_item(s);
    r.animation = in.animation;
    if (in.animation) {
        const AnimationInfo& a = *in.animation;
        r.animation_caption.text(
            "The initial design (left) and the balanced one (right) over one turn, " + std::to_string(a.frames) +
            " frames at " + input_number(a.fps) +
            " frames per second, looped: the point masses, the mechanism's centre of mass and its path, the "
            "shaking force (arrow) and moment (arc) on the base, and the curves of Fig. 3 with a cursor at the "
            "crank angle. Look for the balanced centre of mass nearly still, and its arrow and arc staying "
            "small.");
    }
    r.figures.text.push_back(paragraph(
        Rich()
            .text("Every figure compares the initial design (vermillion, dashed) with the balanced one (blue, solid); "
                  "each is also written beside this report as PDF, SVG and PNG.")
            .text(in.animation ? ""
                               : " No animation was made in this run: an animation.mp4 or animation.gif beside this "
                                 "report is from an earlier run, not of these results.")));
    r.other_figures = other_figure_items(s);

    r.pareto = {"pareto", "The force\u2013moment trade-off", pareto_text(s, front)};
    r.pareto_figure = {"pareto",
                       Rich()
                           .text("The Pareto front of the weighted sum: RMS ")
                           .math(Pi(4))
                           .text(" against RMS ")
                           .math(Pi(5))
                           .text(" of the optimum for each ")
                           .math(nu())
                           .text(". Look for a corner: where the front has one, both coefficients are small at "
                                 "once.")};
    r.pareto_table = pareto_table(s, front);

    r.loads = {"loads", "Joint loads and motor torque", loads_text(s)};
    r.loads_table = loads_table(s);
    r.load_figures = {
        {"joint_loads", joint_loads_caption(s)},
        {"motor_torque", Rich()
                             .text("The torque the motor gives to keep the " + driver_of(s) + "'s speed constant, ")
                             .math(M::sub(M::mi("tau"), M::mi("m")))
                             .text(". Look for the change of its peak, which sizes the motor.")}};

    r.record = {"record", "Record of the run", {}};
    r.record.text.push_back(paragraph(Rich().text("Made by equibal " + in.version + " from " + in.input_label +
                                                  ". The numbers of this report are in the files beside it:")));
    r.optimizer_table = optimizer_table(s);
    r.files = {{"results.json", Rich("every result: designs, peaks, RMS, the optimiser's record, and per state the "
                                     "curves, every joint load, the coefficients and the geometry")},
               {"curves.csv", Rich("the curves of Fig. 3 and the motor torque, one row per state (for pgfplots)")},
               {"pareto.csv", Rich("the optima of the sweep over ").math(nu()).text(" (Table 4)")}};
    r.input_label = in.input_label;
    r.input_text = in.input_text;
    return r;
}

std::vector<std::string> report_figure_names(const Report& r) {
    std::vector<std::string> names = {r.mechanism_figure.name, r.fig3.name};
    for (const FigureItem& f : r.other_figures) names.push_back(f.name);
    names.push_back(r.pareto_figure.name);
    for (const FigureItem& f : r.load_figures) names.push_back(f.name);
    return names;
}

}  // namespace equibal::render
