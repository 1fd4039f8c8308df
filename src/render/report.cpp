#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "figures.hpp"

namespace equibal::render {

namespace {

using std::string;
using M = Math;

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

string minus_sign(string s) {
    string out;
    for (char c : s) out += c == '-' ? string("\u2212") : string(1, c);
    return out;
}

// Numbers of inputs as they were given: up to ten significant digits, no trailing zeros.
string input_number(double v) { return minus_sign(fmt::format("{:.10g}", v == 0.0 ? 0.0 : v)); }

string unit_text(const string& unit) {
    if (unit == "1") return "\u2013";
    if (unit == "N m") return "N\u2009m";
    return unit;
}

Rich bracket_unit(const string& unit) { return Rich().number("[" + unit_text(unit) + "]"); }

double peak_abs(const std::vector<double>& values) {
    double peak = 0.0;
    for (double v : values) peak = std::max(peak, std::abs(v));
    return peak;
}

// RMS over the states without the last (the same pose as the first), as the description's RMS.
double rms_of(const std::vector<double>& values) {
    if (values.size() < 2) return values.empty() ? 0.0 : std::abs(values[0]);
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < values.size(); ++i) sum += values[i] * values[i];
    return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// 100 (1 - after / before), or nullopt when `before` is rounding (then no reduction can be stated).
std::optional<double> reduction(double before, double after, double scale) {
    if (!(before > 1e-9 * scale)) return std::nullopt;
    return 100.0 * (1.0 - after / before);
}

std::optional<double> change(double before, double after, double scale) {
    if (!(before > 1e-9 * scale)) return std::nullopt;
    return 100.0 * (after / before - 1.0);
}

Rich percent_or_dash(std::optional<double> p) { return p ? Rich().number(format_percent(*p)) : Rich("\u2013"); }
Rich change_or_dash(std::optional<double> p) { return p ? Rich().number(signed_percent(*p)) : Rich("\u2013"); }

// `value`, or "= 0" when it is rounding: below 1e-9 of `scale` (the size the quantity has in this problem).
// Digits of rounding say nothing and change with every solver change.
Rich value_or_zero(double value, double scale, int digits = 6) {
    if (scale > 0.0 && std::abs(value) <= 1e-9 * scale) return Rich().math(M::row({M::mo("\u2248"), M::mn("0")}));
    return significant(value, digits);
}

// The scales of the shaking force and torque: m l2 omega^2 and m l2^2 omega^2, with l2 the longest link.
struct ShakingScales {
    double force, torque;
};
ShakingScales shaking_scales(const Solution& s) {
    double length = 0.0;
    for (const Link& l : s.links) length = std::max(length, l.length);
    const double force = s.total_mass * length * s.omega * s.omega;
    return {force, force * length};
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
    struct Line {
        Rich what;
        double initial, balanced, reduction;
        const char* unit;
    };
    const Line lines[] = {
        {Rich("Peak shaking torque"), s.initial.peak.torque, s.balanced.peak.torque, s.reduction_percent.torque, "N m"},
        {Rich("Peak shaking force along ").math(M::mi("x")), s.initial.peak.force_x, s.balanced.peak.force_x,
         s.reduction_percent.force_x, "N"},
        {Rich("Peak shaking force along ").math(M::mi("y")), s.initial.peak.force_y, s.balanced.peak.force_y,
         s.reduction_percent.force_y, "N"},
    };
    const ShakingScales scales = shaking_scales(s);
    for (std::size_t k = 0; k < 3; ++k) {
        const Line& l = lines[k];
        const double scale = k == 0 ? scales.torque : scales.force;
        Rich r;
        r.append(l.what)
            .text(": ")
            .append(significant(l.initial))
            .text(" \u2192 ")
            .append(value_or_zero(l.balanced, scale))
            .text(" " + unit_text(l.unit) + ", reduced by ")
            .number(format_percent(l.reduction))
            .text(".");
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
    t.caption.text("Table 1. The mechanism: lengths, masses, speed and slide line (the inputs; ")
        .math(M::mi("e"))
        .text(", ")
        .math(omega())
        .text(" and ")
        .math(M::mi("m"))
        .text(" follow from them).");
    t.header = {Rich("Symbol"), Rich("Quantity"), Rich("Value"), Rich("Unit")};
    t.align = "llrl";
    for (const Parameter& p : s.parameters) {
        string value;
        if (p.values.size() == 1) {
            value = input_number(p.values[0]);
        } else {
            value = "(";
            for (std::size_t i = 0; i < p.values.size(); ++i) value += (i ? ", " : "") + input_number(p.values[i]);
            value += ")";
        }
        t.rows.push_back(row_of({Rich().math(parameter_symbol(p.symbol)), Rich(p.description), Rich().number(value),
                                 Rich(unit_text(p.unit))}));
    }
    return t;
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
    b.push_back(paragraph(
        Rich()
            .bold("Natural coordinates (Eq. 3\u20134).")
            .text(" The positions ")
            .math(M::row({M::bold("q"), M::mo("="),
                          M::sup(M::row({M::mo("["), M::sym("x", "B"), M::mo("\u2009"), M::sym("y", "B"),
                                         M::mo("\u2009"), M::sym("x", "C"), M::mo("\u2009"), M::sym("y", "C"),
                                         M::mo("\u2009"), phi(), M::mo("]")}),
                                 M::mi("T"))}))
            .text(" satisfy the constraints ")
            .math(M::row({M::mi("Phi"), M::mo("("), M::bold("q"), M::mo(")"), M::mo("="), M::bold("0")}))
            .text(" (the coupler's length, C on the slide line, B on the crank at the angle ")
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
    b.push_back(paragraph(
        Rich()
            .bold("Davies' method and the shaking screw (Eq. 5).")
            .text(" The mechanism is a network of couplings: the revolute joints O, B and C, the slide P, the motor M, "
                  "and each link's inertial screw as a known action. One cut-set around each moving body gives nine "
                  "linear equations for the nine unknown magnitudes (two per joint, the slide's force and couple, the "
                  "motor torque) at every crank angle. The actions on the ground of the couplings that touch it "
                  "sum to the shaking screw, the load the mechanism puts on its base:")));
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
            .text(", the crank speed ")
            .math(omega())
            .text(" and the slider's distance ")
            .math(M::row({M::mi("x"), M::mo("="), M::mo("|"), M::mi("O"), M::mi("C"), M::mo("|")}))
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
            .math(M::row({M::mi("m"), M::sym("x", "C"), M::mo(","), M::mi("m"), M::sym("y", "C"), M::mo(","),
                          M::mi("m"), M::mo("("), squared(M::mi("r")), M::mo("+"), squared(M::sym("x", "C")),
                          M::mo("+"), squared(M::sym("y", "C")), M::mo(")")}))
            .text(", so the sum collapses once to a small quadratic form; a variable whose row of that form is zero "
                  "has no effect and is reported as such instead of being given an arbitrary value.")));
    return b;
}

// Why a variable has no effect, in terms the reader can check: the cases that occur for a slider-crank
// driven at constant speed, and the general statement otherwise.
Rich no_effect_reason(const Solution& s, const DesignVariable& v) {
    const JointInfo* motor = motor_of(s);
    const bool driven = motor != nullptr && motor->to == v.link;
    const bool radius = v.role.rfind("radius", 0) == 0;
    const bool centre = v.role.rfind("centre of mass", 0) == 0;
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
    for (std::size_t i = 0; i < s.design.size(); ++i) {
        const DesignVariable& v = s.design[i];
        Rich optimum;
        optimum.number(fixed(z[i], 15));
        if (v.no_effect) optimum.text("\u2009*");
        std::vector<Rich> cells = {Rich().math(variable_symbol(v.name)), Rich().number(fixed(v.lower, 15)),
                                   Rich().number(fixed(v.upper, 15)), Rich().number(fixed(z0[i], 15)), optimum};
        if (paper_case)
            cells.push_back(Rich().number(i < paper.optimum.size() ? minus_sign(string(paper.optimum[i])) : ""));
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
            "Table 3. The shaking screw (Eq. 5): peak (largest absolute value over the turn) and RMS, initial "
            "and balanced, and the reduction")
        .text(paper_case ? ", beside the reductions the paper reports (Sec. 4)." : ".");
    t.header = {Rich("Quantity"), Rich("Peak, initial"), Rich("Peak, balanced"), Rich("Reduction")};
    t.align = "lrrr";
    if (paper_case) {
        t.header.push_back(Rich("Paper"));
        t.align += "r";
    }
    for (const char* h : {"RMS, initial", "RMS, balanced", "Reduction"}) t.header.push_back(Rich(h));
    t.align += "rrr";
    // The scales below which a value is rounding, as the description's reductions use.
    const ShakingScales scales = shaking_scales(s);
    const double force_scale = scales.force, torque_scale = scales.torque;
    struct Q {
        Rich name;
        const char* unit;
        double peak_i, peak_b, reduction, rms_i, rms_b, scale;
        std::string_view paper;
    };
    const Q rows[] = {
        {Rich("Torque ").math(tau_sh()), "N m", s.initial.peak.torque, s.balanced.peak.torque,
         s.reduction_percent.torque, s.initial.rms.torque, s.balanced.rms.torque, torque_scale, paper.torque_reduction},
        {Rich("Force ").math(F_sh("x")), "N", s.initial.peak.force_x, s.balanced.peak.force_x,
         s.reduction_percent.force_x, s.initial.rms.force_x, s.balanced.rms.force_x, force_scale,
         paper.force_x_reduction},
        {Rich("Force ").math(F_sh("y")), "N", s.initial.peak.force_y, s.balanced.peak.force_y,
         s.reduction_percent.force_y, s.initial.rms.force_y, s.balanced.rms.force_y, force_scale,
         paper.force_y_reduction},
    };
    for (const Q& q : rows) {
        std::vector<Rich> cells = {Rich(q.name).text(" ").append(bracket_unit(q.unit)),
                                   value_or_zero(q.peak_i, q.scale), value_or_zero(q.peak_b, q.scale),
                                   Rich().number(format_percent(q.reduction))};
        if (paper_case) cells.push_back(Rich().number(string(q.paper) + "\u2009%"));
        cells.push_back(value_or_zero(q.rms_i, q.scale));
        cells.push_back(value_or_zero(q.rms_b, q.scale));
        cells.push_back(percent_or_dash(reduction(q.rms_i, q.rms_b, q.scale)));
        t.rows.push_back(row_of(std::move(cells)));
    }
    t.notes.push_back(
        Rich("Reductions are 100 (1 \u2212 balanced / initial), truncated to two decimals so that "
             "99.999 % does not print as 100 %; a peak that is only rounding counts as no reduction. ")
            .math(M::row({M::mo("\u2248"), M::mn("0")}))
            .text(": zero to rounding, below ")
            .math(M::sup(M::mn("10"), M::mn("-9")))
            .text(" of ")
            .math(M::row({M::mi("m"), M::sym("l", "2"), M::sup(omega(), M::mn("2"))}))
            .text(" for a force and of ")
            .math(M::row({M::mi("m"), M::subsup(M::mi("l"), M::mn("2"), M::mn("2")), M::sup(omega(), M::mn("2"))}))
            .text(" for a torque."));
    return t;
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
        .text(" at the optimum. RMS values are over one turn (the repeated last state left out).");
    b.push_back(paragraph(std::move(r)));
    // What remains: the component with the largest balanced peak relative to its initial one. Along the
    // slide, that is the reciprocating mass, which moving mass within the links cannot cancel.
    const double kept_x = s.initial.peak.force_x > 0 ? s.balanced.peak.force_x / s.initial.peak.force_x : 0.0;
    const double kept_y = s.initial.peak.force_y > 0 ? s.balanced.peak.force_y / s.initial.peak.force_y : 0.0;
    const bool along_x = kept_x >= kept_y;
    bool along_slide = false;
    for (const Guide& g : s.guides)
        along_slide = along_slide || (along_x ? std::abs(g.direction.x()) >= std::abs(g.direction.y())
                                              : std::abs(g.direction.y()) > std::abs(g.direction.x()));
    Rich rest;
    rest.text("The largest part left is the force along ")
        .math(M::mi(along_x ? "x" : "y"))
        .text(" (" + fixed(100.0 * std::max(kept_x, kept_y), 1) + " % of its initial peak)");
    if (along_slide)
        rest.text(
            ", the direction of the slide: redistributing mass within the links can move their centres of mass "
            "but not the mass that reciprocates with the slider.");
    else
        rest.text(".");
    b.push_back(paragraph(std::move(rest)));
    if (paper_case) {
        Rich p;
        p.text("The paper reports reductions of 99.99, 65.93 and 98.7 % for its case (Sec. 4); this run's are ")
            .number(format_percent(s.reduction_percent.torque))
            .text(", ")
            .number(format_percent(s.reduction_percent.force_x))
            .text(" and ")
            .number(format_percent(s.reduction_percent.force_y))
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
            "the paper's Fig. 3. Look for how far each solid curve lies inside its dashed one: the peaks fall by ")
        .number(format_percent(s.reduction_percent.torque))
        .text(", ")
        .number(format_percent(s.reduction_percent.force_x))
        .text(" and ")
        .number(format_percent(s.reduction_percent.force_y))
        .text(".");
    return {"fig3", std::move(c)};
}

std::vector<FigureItem> other_figure_items(const Solution& s) {
    std::vector<FigureItem> out;
    const bool x_dominates = s.balanced.peak.force_x >= s.balanced.peak.force_y;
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
                       .text(" of both designs at every state, whose squares Eq. 8 sums; (c) the kinematic groups ")
                       .math(Pi(1))
                       .text(", ")
                       .math(Pi(2))
                       .text(" and ")
                       .math(Pi(3))
                       .text(", the same for both designs. Look for (b) flat at zero when the moment is balanced.")});
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// The force-moment trade-off

bool same_value(double a, double b, double scale) { return std::abs(a - b) <= 1e-6 * scale + 1e-12; }

std::vector<Block> pareto_text(const Solution& s, const std::vector<ParetoPoint>& front) {
    std::vector<Block> b;
    if (front.empty()) return b;
    double best4 = std::numeric_limits<double>::infinity(), best5 = best4, worst4 = 0.0, worst5 = 0.0;
    for (const ParetoPoint& p : front) {
        best4 = std::min(best4, p.rms_force_coefficient);
        best5 = std::min(best5, p.rms_torque_coefficient);
        worst4 = std::max(worst4, p.rms_force_coefficient);
        worst5 = std::max(worst5, p.rms_torque_coefficient);
    }
    const double scale4 = std::max(worst4, 1e-300), scale5 = std::max(worst5, 1e-300);
    auto value = [](double v, double scale) { return v <= 1e-9 * scale ? Rich("0 (to rounding)") : significant(v, 4); };
    // The optima that reach both least RMS coefficients at once (the utopia point).
    std::vector<const ParetoPoint*> ideal;
    for (const ParetoPoint& p : front)
        if (same_value(p.rms_force_coefficient, best4, scale4) && same_value(p.rms_torque_coefficient, best5, scale5))
            ideal.push_back(&p);
    Rich intro;
    intro.text("Each point is the optimum for one ")
        .math(nu())
        .text(" of " + std::to_string(front.size()) + " from 0 to 1 (")
        .italic("equibal sweep")
        .text("), placed by the RMS over the turn of its force coefficient ")
        .math(Pi(4))
        .text(" and torque coefficient ")
        .math(Pi(5))
        .text(". Optima that coincide are labelled together; this run's ")
        .math(nu())
        .text(" is ringed.");
    b.push_back(paragraph(std::move(intro)));
    Rich what;
    if (!ideal.empty()) {
        what.text("For ")
            .math(M::row({nu(), M::mo("="), M::mn(input_number(ideal.front()->nu))}))
            .text(ideal.size() > 1 ? " to " : "");
        if (ideal.size() > 1) what.math(M::mn(input_number(ideal.back()->nu)));
        what.text(" the optimum reaches the least RMS ")
            .math(Pi(4))
            .text(" (")
            .append(value(best4, scale4))
            .text(") and the least RMS ")
            .math(Pi(5))
            .text(" (")
            .append(value(best5, scale5))
            .text(") of the whole front at once: force and moment balancing do not compete there, so the choice of ")
            .math(nu())
            .text(" within that range does not matter. ");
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
    const ParetoPoint* chosen = nullptr;
    for (const ParetoPoint& p : front)
        if (std::abs(p.nu - s.nu) < 1e-12) chosen = &p;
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
    if (chosen == nullptr) {
        here.text("; it is not one of the swept values.");
    } else if (std::find(ideal.begin(), ideal.end(), chosen) != ideal.end()) {
        here.text(": nothing is given up in either coefficient.");
    } else {
        here.text(": ")
            .append(change_or_dash(change(best4, chosen->rms_force_coefficient, scale4)))
            .text(" in RMS ")
            .math(Pi(4))
            .text(" and ")
            .append(value(chosen->rms_torque_coefficient - best5, scale5))
            .text(" above the least RMS ")
            .math(Pi(5))
            .text(" of the front.");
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
        .text(" (pareto.csv): objective, RMS coefficients and the peak reductions; this run's ")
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
                    Rich().number(format_percent(p.reduction_percent.torque)),
                    Rich().number(format_percent(p.reduction_percent.force_x)),
                    Rich().number(format_percent(p.reduction_percent.force_y))},
                   std::abs(p.nu - s.nu) < 1e-12));
    }
    t.notes.push_back(Rich("The last three columns are the peak reductions of the shaking torque and force. ")
                          .math(M::row({M::mo("\u2248"), M::mn("0")}))
                          .text(": zero to rounding, below ")
                          .math(M::sup(M::mn("10"), M::mn("-9")))
                          .text(" of the column's largest value."));
    return t;
}

// ---------------------------------------------------------------------------------------------------------
// What balancing costs the bearings and the motor

struct JointPeaks {
    const JointInfo* joint;
    double initial, balanced;  // peak force magnitude [N] (or |torque| for the motor)
    double rms_initial, rms_balanced;
    std::optional<double> change;
};

std::vector<JointPeaks> joint_peaks(const Solution& s) {
    std::vector<JointPeaks> out;
    const ShakingScales scales = shaking_scales(s);
    const double force_scale = scales.force, l2 = scales.torque / scales.force;
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        const JointInfo& info = s.joints[j];
        const JointLoadSeries& a = s.initial.joint_loads[j];
        const JointLoadSeries& b = s.balanced.joint_loads[j];
        JointPeaks p{&info, 0, 0, 0, 0, std::nullopt};
        const bool motor = info.kind == "motor";
        const std::vector<double>& series_a = motor ? a.components[0] : a.force_magnitude;
        const std::vector<double>& series_b = motor ? b.components[0] : b.force_magnitude;
        p.initial = peak_abs(series_a);
        p.balanced = peak_abs(series_b);
        p.rms_initial = rms_of(series_a);
        p.rms_balanced = rms_of(series_b);
        p.change = change(p.initial, p.balanced, motor ? force_scale * l2 : force_scale);
        out.push_back(p);
    }
    return out;
}

Table loads_table(const Solution& s) {
    Table t;
    t.id = "table-5";
    t.title = "Table 5: joint loads and motor torque";
    t.caption.text(
        "Table 5. Joint loads and motor torque: peak and RMS over the turn, initial and balanced, and the "
        "change of the peak (the force's magnitude at a joint, the torque of the motor).");
    t.header = {Rich("Joint"),  Rich("Acts"),         Rich("Peak, initial"), Rich("Peak, balanced"),
                Rich("Change"), Rich("RMS, initial"), Rich("RMS, balanced"), Rich("Unit")};
    t.align = "llrrrrrl";
    for (const JointPeaks& p : joint_peaks(s)) {
        const JointInfo& j = *p.joint;
        const bool motor = j.kind == "motor";
        Rich name = Rich().math(M::mi(j.name));
        name.text(motor ? " (motor)" : j.kind == "prismatic" ? " (slide)" : "");
        t.rows.push_back(row_of({name, Rich(j.from + " on " + j.to), significant(p.initial), significant(p.balanced),
                                 change_or_dash(p.change), significant(p.rms_initial), significant(p.rms_balanced),
                                 Rich().number(motor ? unit_text("N m") : "N")}));
    }
    t.notes.push_back(
        Rich("Each load is the action of the first body on the second; the slide's couple is left out "
             "(its force is normal to the slide)."));
    return t;
}

std::vector<Block> loads_text(const Solution& s) {
    std::vector<Block> b;
    const std::vector<JointPeaks> peaks = joint_peaks(s);
    const JointPeaks* worst = nullptr;
    const JointPeaks* best = nullptr;
    const JointPeaks* motor = nullptr;
    for (const JointPeaks& p : peaks) {
        if (p.joint->kind == "motor") {
            motor = &p;
            continue;
        }
        if (!p.change) continue;
        if (worst == nullptr || *p.change > *worst->change) worst = &p;
        if (best == nullptr || *p.change < *best->change) best = &p;
    }
    Rich r;
    r.text("Balancing moves mass, and the bearings carry the inertia of the moved mass. ");
    if (worst != nullptr && *worst->change > 0.0) {
        r.text("The largest rise is at ")
            .math(M::mi(worst->joint->name))
            .text(" (" + worst->joint->from + " on " + worst->joint->to + "), whose peak goes from ")
            .append(significant(worst->initial, 4))
            .text(" to ")
            .append(significant(worst->balanced, 4))
            .text(" N (")
            .number(signed_percent(*worst->change))
            .text(")");
        if (best != nullptr && best != worst && *best->change < 0.0) {
            r.text("; the peak at ")
                .math(M::mi(best->joint->name))
                .text(" falls by ")
                .number(format_percent(-*best->change));
        }
        r.text(". Bearings are rated for the balanced peaks of Table 5, not the initial ones.");
    } else if (worst != nullptr) {
        r.text("Here no joint's peak load rises: the largest change is ")
            .number(signed_percent(*worst->change))
            .text(" at ")
            .math(M::mi(worst->joint->name))
            .text(".");
    }
    // A peak can fall while the load's RMS rises: the bearing's wear follows the RMS.
    const JointPeaks* rms_rise = nullptr;
    for (const JointPeaks& p : peaks) {
        if (p.joint->kind == "motor" || !(p.rms_initial > 0.0)) continue;
        const double rise = p.rms_balanced / p.rms_initial - 1.0;
        if (rise > 0.005 && (rms_rise == nullptr || rise > rms_rise->rms_balanced / rms_rise->rms_initial - 1.0))
            rms_rise = &p;
    }
    if (rms_rise != nullptr) {
        r.text(" The RMS load, which the bearing's wear follows, does rise at ")
            .math(M::mi(rms_rise->joint->name))
            .text(": from ")
            .append(significant(rms_rise->rms_initial, 4))
            .text(" to ")
            .append(significant(rms_rise->rms_balanced, 4))
            .text(" N (")
            .number(signed_percent(100.0 * (rms_rise->rms_balanced / rms_rise->rms_initial - 1.0)))
            .text(").");
    }
    b.push_back(paragraph(std::move(r)));
    if (motor != nullptr) {
        Rich m;
        m.text("The motor's peak torque goes from ")
            .append(significant(motor->initial, 4))
            .text(" to ")
            .append(significant(motor->balanced, 4))
            .text(" N\u2009m (")
            .append(change_or_dash(motor->change))
            .text("), its RMS from ")
            .append(significant(motor->rms_initial, 4))
            .text(" to ")
            .append(significant(motor->rms_balanced, 4))
            .text(" N\u2009m; the peak power it must deliver at ")
            .math(M::row({omega(), M::mo("="), M::mn(fixed(s.omega, 2))}))
            .text(" rad/s is ")
            .append(significant(motor->balanced * s.omega, 4))
            .text(
                " W. With no friction and no load on the slider, its mean power over a turn is zero either way: the "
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
    t.rows.push_back(row_of({Rich("Projected gradient norm"), significant(o.projected_gradient_norm, 3)}));
    t.rows.push_back(row_of({Rich("Global optimum"), Rich(o.global)}));
    t.rows.push_back(row_of(
        {Rich("Flat directions"), Rich(o.flat_directions == 0 ? string("none: the optimum is unique")
                                                              : std::to_string(o.flat_directions) +
                                                                    ": one of a family of equally good designs")}));
    return t;
}

}  // namespace

std::string fixed(double value, int decimals) {
    string s = fmt::format("{:.{}f}", value, decimals);
    if (s.find_first_not_of("-0.") == string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.000"
    return minus_sign(s);
}

Rich significant(double value, int digits) {
    Rich r;
    if (value == 0.0 || !std::isfinite(value)) return r.number(value == 0.0 ? "0" : fmt::format("{}", value));
    const double magnitude = std::abs(value);
    if (magnitude >= 1e-3 && magnitude < 1e6) {
        // %g turns to an exponent once the integer part has more digits than the precision: keep them all.
        const int integer_digits = static_cast<int>(std::floor(std::log10(magnitude))) + 1;
        return r.number(minus_sign(fmt::format("{:.{}g}", value, std::max(digits, integer_digits))));
    }
    // m x 10^e, with the exponent as a superscript.
    int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    double mantissa = value / std::pow(10.0, exponent);
    string m = fmt::format("{:.{}g}", mantissa, std::max(digits - 4, 2));
    if (m == "10" || m == "-10") {  // rounding carried into the next power
        ++exponent;
        m = value < 0 ? "-1" : "1";
    }
    return r.math(M::row({M::mn(m), M::mo("x"), M::sup(M::mn("10"), M::mn(std::to_string(exponent)))}));
}

std::string signed_percent(double percent) {
    const string number = fixed(std::abs(percent), 2);
    return string(percent >= 0.005 ? "+" : percent <= -0.005 ? "\u2212" : "") + number + "\u2009%";
}

Report build_report(const ReportInputs& in) {
    const Solution& s = *in.solution;
    const std::vector<ParetoPoint> no_front;
    const std::vector<ParetoPoint>& front = in.front != nullptr ? *in.front : no_front;
    Report r;
    r.name = s.name;
    r.version = in.version;
    r.subtitle = subtitle_of(s, in);
    r.highlights = highlights_of(s);

    r.mechanism = {"mechanism", "The mechanism", {}};
    r.mechanism.text.push_back(paragraph(
        Rich()
            .text("A crank ")
            .math(M::mi("OB"))
            .text(" driven at constant speed by a motor at ")
            .math(M::mi("O"))
            .text(", a coupler ")
            .math(M::mi("BC"))
            .text(" and a slider at ")
            .math(M::mi("C"))
            .text(" on a straight guide (the paper's Fig. 2). Table 1 lists the inputs; the drawing shows the linkage "
                  "with the point masses of both designs, three per link (Sec. 2).")));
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
    r.design.text.push_back(paragraph(
        Rich().text("The six variables of Eq. 1 set the two links' inertia; their bounds and initial guess are the "
                    "inputs, in the form of the paper's Table 2. The optimiser (its record is Table 6) moves only the "
                    "variables that have an effect.")));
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
            .text(in.animation ? "" : " No animation was made in this run.")));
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
        {"joint_loads", Rich("The force magnitude at the joints O, B and C and on the slide over one turn, with each "
                             "peak's change. Look for the joints whose balanced curve lies above the initial one.")},
        {"motor_torque", Rich()
                             .text("The torque the motor gives to keep the crank's speed constant, ")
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
