// fig3.tex: Fig. 3 as a pgfplots picture that reads curves.csv, for LaTeX to typeset (figures.hpp).
//
// It is fig3.pdf's twin: rather than lay the figure out again with pgfplots' own rules (other tick steps,
// other margins, other places for the notes), it draws fig3_figure once under a PlotRecorder and writes
// what the plot layer decided, in points: each panel's axes rectangle and data range, its ticks and their
// labels as the figure prints them, the shared legend's entries, the panel labels, and the notes' boxes
// where they cover no data. pgfplots then only draws the axes, the grid and the curves from curves.csv.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "figures.hpp"
#include "../plot/numbers.hpp"

namespace equibal::render {

namespace {

std::string tex_number(double value, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    const std::string s = buffer;
    return s.find_first_not_of("-0.") == std::string::npos ? std::string(1, '0') : s;  // no "-0.000"
}

// A value in the data's units (ticks, the axes' ranges): ten significant digits, in pgfplots' e-notation
// beyond, so that a load of 1e-13 N or 1e21 N keeps its digits (issue 21).
std::string data_number(double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.10g", value == 0.0 ? 0.0 : value);
    return buffer;
}

// TeX's big points: the figures' points are PostScript's (1/72 in); TeX's pt is 1/72.27 in.
std::string pt(double value) { return tex_number(value, 3) + "bp"; }

int byte(double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

std::string rgb(const Colour& c) {
    return "{rgb,255:red," + std::to_string(byte(c.r)) + ";green," + std::to_string(byte(c.g)) + ";blue," +
           std::to_string(byte(c.b)) + "}";
}

std::string tex_colour(const char* name, const Colour& c) {
    return std::string("\\definecolor{") + name + "}{RGB}{" + std::to_string(byte(c.r)) + "," + std::to_string(byte(c.g)) +
           "," + std::to_string(byte(c.b)) + "}%\n";
}

// The colour's name when it is one of the designs' (defined at the top of the file), else an rgb spec.
std::string colour_of(const Colour& c) {
    auto same = [](const Colour& a, const Colour& b) { return byte(a.r) == byte(b.r) && byte(a.g) == byte(b.g) && byte(a.b) == byte(b.b); };
    if (same(c, kInitialColour)) return "equibalinitial";
    if (same(c, kBalancedColour)) return "equibalbalanced";
    return rgb(c);
}

std::string dash_pattern(const Dash& dash) {
    if (dash.count == 0) return "solid";
    std::string out = "dash pattern=";
    for (int i = 0; i < dash.count; ++i) out += std::string(i % 2 == 0 ? "on " : " off ") + tex_number(dash.lengths[i], 2) + "bp";
    return out;
}

// Markup of the plot layer (text.hpp: <b>, <i>, the numbers module's thin space, minus sign, "%") in TeX.
std::string tex_text(const std::string& text) {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        auto at = [&](std::string_view s) { return text.compare(i, s.size(), s) == 0; };
        if (at(kThinSpace)) out += "\\,", i += kThinSpace.size();
        else if (at(kMinus)) out += "$-$", i += kMinus.size();
        else if (at("<b>")) out += "\\textbf{", i += 3;
        else if (at("<i>")) out += "\\textit{", i += 3;
        else if (at("</b>") || at("</i>")) out += "}", i += 4;
        else if (at("&amp;")) out += "\\&", i += 5;
        else if (text[i] == '%' || text[i] == '&' || text[i] == '#' || text[i] == '_') out += std::string("\\") + text[i++];
        else out += text[i++];
    }
    return out;
}

std::string font(double size) {
    return "\\fontsize{" + tex_number(size, 1) + "}{" + tex_number(1.2 * size, 1) + "}\\selectfont";
}

std::string list(const std::vector<double>& values) {
    std::string out;
    for (double v : values) {
        if (!out.empty()) out += ',';
        out += data_number(v);
    }
    return out;
}

std::string tick_labels(const Ticks& ticks) {
    std::string out;
    for (double v : ticks.values) {
        if (!out.empty()) out += ',';
        out += '{';
        out += tex_text(tick_label(v, ticks));
        out += '}';
    }
    return out;
}

std::string exponent_text(int exponent) { return "$\\times 10^{" + std::to_string(exponent) + "}$"; }

// What the figure's panels say, in TeX (the plot layer's labels are Pango markup with Unicode symbols).
struct PanelWords {
    const char* column;  // curves.csv: <column>_initial, <column>_balanced
    const char* ylabel;
};
constexpr PanelWords kPanelWords[3] = {
    {"torque", "Shaking torque $\\tau_\\mathrm{sh}$ [N\\,m]"},
    {"force_x", "Shaking force $F_{\\mathrm{sh},x}$ [N]"},
    {"force_y", "Shaking force $F_{\\mathrm{sh},y}$ [N]"},
};
constexpr const char* kXLabel = "Crank angle $\\varphi$ [$^\\circ$]";

}  // namespace

std::string fig3_tex(const Solution& solution, const SizePreset& preset) {
    const Figure figure = fig3_figure(solution, preset);
    PlotRecorder recorder;
    cairo_surface_destroy(record(figure));
    if (recorder.plots().size() != 3 || recorder.legends().size() != 1)
        throw std::logic_error("fig3_tex: fig3 did not draw three panels under one legend");
    const PlotStyle style = plot_style(preset);
    const double W = figure.width_pt, H = figure.height_pt;
    auto X = [](double x) { return pt(x); };
    auto Y = [H](double y) { return pt(H - y); };  // the page's y runs down, TikZ's up
    auto at = [&](double x, double y) {
        std::string point = "(";  // appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that
        point += X(x);
        point += ',';
        point += Y(y);
        point += ')';
        return point;
    };

    std::string tex;
    tex += "% Fig. 3 typeset by pgfplots from curves.csv, written by equibal plot and run (" + std::string(preset.name) +
           " preset): the twin of fig3.pdf, " + tex_number(W / kPointsPerMillimetre, 1) + " mm x " +
           tex_number(H / kPointsPerMillimetre, 1) + " mm,\n";
    tex += "% with its axes, ticks, legend and notes where fig3.pdf has them. It is as wide as a two-column page's\n";
    tex += "% text (\\textwidth), so it goes in a figure* (in one column, scale it: \\resizebox{\\linewidth}{!}{...}).\n";
    tex += "% Preamble: \\usepackage{pgfplots} \\pgfplotsset{compat=1.16}\n";
    tex += "% Use: \\begin{figure*} \\centering \\input{fig3.tex} \\caption{...} \\end{figure*}\n";
    tex += "% curves.csv is looked for beside the main .tex file; define \\equibalcurves before \\input to change that.\n";
    tex += "\\providecommand{\\equibalcurves}{curves.csv}%\n";
    tex += tex_colour("equibalinitial", kInitialColour);
    tex += tex_colour("equibalbalanced", kBalancedColour);
    tex += tex_colour("equibalgrid", kGridColour);
    tex += "\\begin{tikzpicture}[x=1bp, y=1bp, inner sep=0pt, outer sep=0pt]\n";
    tex += "\\pgfplotsset{equibal axis/.style={\n";
    tex += "  scale only axis, anchor=south west, clip=true, axis on top=false,\n";
    tex += "  axis line style={line width=" + pt(kAxisLineWidth) + ", black},\n";
    tex += "  every tick/.style={line width=" + pt(kAxisLineWidth) + ", black}, major tick length=" + pt(kTickLength) +
           ", tick align=outside, tick pos=left, minor tick num=0,\n";
    tex += "  grid=major, major grid style={line width=" + pt(kGridLineWidth) + ", equibalgrid},\n";
    tex += "  tick label style={font=" + font(style.tick_label_size) + ", inner sep=0pt, outer sep=0pt},\n";
    tex += "  xticklabel shift=" + pt(2.0) + ", yticklabel shift=" + pt(2.0) + ",\n";
    tex += "  scaled ticks=false, table/col sep=comma, table/x=crank_angle_deg, unbounded coords=jump,\n";
    tex += "  every axis plot/.append style={line width=" + pt(kDataLineWidth) + ", mark=none, line join=round},\n";
    tex += "}}\n";
    // The page: exactly fig3.pdf's size, whatever a label's TeX width.
    tex += "\\useasboundingbox (0,0) rectangle " + at(W, 0) + ";\n";

    for (int k = 0; k < 3; ++k) {
        const DrawnPlot& p = recorder.plots()[static_cast<std::size_t>(k)];
        const Frame& f = p.frame;
        const PanelWords& words = kPanelWords[k];
        tex += "% (" + std::string(1, static_cast<char>('a' + k)) + ")\n";
        tex += "\\begin{axis}[equibal axis, at={" + at(f.box.x, f.box.bottom()) + "}, width=" + pt(f.box.width) +
               ", height=" + pt(f.box.height) + ",\n";
        tex += "  xmin=" + data_number(f.x0) + ", xmax=" + data_number(f.x1) + ", ymin=" + data_number(f.y0) +
               ", ymax=" + data_number(f.y1) + ",\n";
        tex += "  xtick={" + list(p.x_ticks.values) + "}, xticklabels={" + tick_labels(p.x_ticks) + "},\n";
        tex += "  ytick={" + list(p.y_ticks.values) + "}, yticklabels={" + tick_labels(p.y_ticks) + "}]\n";
        if (f.y0 < 0.0 && f.y1 > 0.0)  // the zero line, a little darker than the grid, as a reference
            tex += "\\draw[line width=" + pt(kGridLineWidth) + ", color={rgb,1:red,0.6;green,0.6;blue,0.6}] (axis cs:" +
                   data_number(f.x0) + ",0) -- (axis cs:" + data_number(f.x1) + ",0);\n";
        for (const DrawnSeries& s : p.series) {
            const std::string suffix = s.label == "initial" ? "_initial" : "_balanced";
            tex += "\\addplot[color=" + colour_of(s.colour) + ", " + dash_pattern(s.dash) + "] table[y=" + words.column +
                   suffix + "]{\\equibalcurves};\n";
        }
        tex += "\\end{axis}\n";
        // Labels where the plot layer sets them: the x label's bottom on the panel's bottom, centred under the
        // axes; the y label's top on the panel's left edge; the panel label above the axes' top-left.
        tex += "\\node[anchor=south, font=" + font(style.label_size) + "] at " + at(f.box.x + 0.5 * f.box.width, p.outer.bottom()) +
               " {" + kXLabel + "};\n";
        tex += "\\node[anchor=north, rotate=90, font=" + font(style.label_size) + "] at " +
               at(p.outer.x, f.box.y + 0.5 * f.box.height) + " {" + words.ylabel + "};\n";
        if (!p.panel_label.empty())
            tex += "\\node[anchor=south west, font=" + font(style.label_size) + "] at " + at(p.outer.x, p.panel_label_bottom) +
                   " {" + tex_text(p.panel_label) + "};\n";
        if (p.y_ticks.exponent != 0)
            tex += "\\node[anchor=south west, font=" + font(style.tick_label_size) + "] at " + at(f.box.x, f.box.y - 1.0) +
                   " {" + exponent_text(p.y_ticks.exponent) + "};\n";
        if (p.x_ticks.exponent != 0)
            tex += "\\node[anchor=north east, font=" + font(style.tick_label_size) + "] at " +
                   at(f.box.right(), f.box.bottom() + kTickLength + 2.0 + style.tick_label_size) + " {" +
                   exponent_text(p.x_ticks.exponent) + "};\n";
        // The notes on their white box, which the plot layer put where it covers no data.
        if (!p.notes.empty()) {
            const Rect& b = p.notes_box;
            tex += "\\fill[white] " + at(b.x, b.bottom()) + " rectangle " + at(b.right(), b.y) + ";\n";
            for (std::size_t i = 0; i < p.notes.size(); ++i)
                tex += "\\node[anchor=north west, font=" + font(style.tick_label_size) + "] at " +
                       at(b.x + p.notes_padding, b.y + p.notes_padding + static_cast<double>(i) * p.notes_line_height) + " {" +
                       tex_text(p.notes[i]) + "};\n";
        }
    }
    // The legend shared by the row, centred above the panels.
    const DrawnLegend& legend = recorder.legends().front();
    tex += "% the legend\n";
    for (std::size_t i = 0; i < legend.entries.size(); ++i) {
        const LegendEntry& e = legend.entries[i];
        const double x = legend.sample_x[i], y = legend.middle_y[i];
        tex += "\\draw[color=" + colour_of(e.colour) + ", " + dash_pattern(e.dash) + ", line width=" + pt(e.line_width) +
               "] " + at(x, y) + " -- " + at(x + legend.sample_length, y) + ";\n";
        tex += "\\node[anchor=west, font=" + font(style.label_size) + "] at " + at(x + legend.sample_length + legend.sample_gap, y) +
               " {" + tex_text(e.label) + "};\n";
    }
    tex += "\\end{tikzpicture}%\n";
    return tex;
}

}  // namespace equibal::render
