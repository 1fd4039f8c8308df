// fig3.tex: Fig. 3 as a pgfplots picture that reads curves.csv, for LaTeX to typeset (figures.hpp).
#include <cmath>
#include <cstdio>
#include <string>

#include "figures.hpp"
#include "numbers.hpp"

namespace equibal::render {

namespace {

std::string tex_number(double value, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return buffer;
}

std::string tex_colour(const char* name, const Colour& c) {
    auto byte = [](double v) { return std::to_string(static_cast<int>(v * 255.0 + 0.5)); };
    return std::string("\\definecolor{") + name + "}{RGB}{" + byte(c.r) + "," + byte(c.g) + "," + byte(c.b) + "}\n";
}

// Text of the numbers module (numbers.hpp) in TeX: its thin space, minus sign and "%".
std::string tex_text(const std::string& text) {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        if (text.compare(i, kThinSpace.size(), kThinSpace) == 0) out += "\\,", i += kThinSpace.size();
        else if (text.compare(i, kMinus.size(), kMinus) == 0) out += "$-$", i += kMinus.size();
        else if (text[i] == '%') out += "\\%", ++i;
        else out += text[i++];
    }
    return out;
}

}  // namespace

std::string fig3_tex(const Solution& solution, const SizePreset& preset) {
    // Three axes of equal width across the text width, 10 mm between them for the y labels.
    const double total = preset.double_column_mm, gap = 16.0;
    const double axis_width = (total - 2 * gap - 12.0) / 3.0, axis_height = 0.62 * axis_width;
    std::string tex;
    tex += "% Fig. 3 typeset by pgfplots from curves.csv, written by equibal plot (" + std::string(preset.name) +
           " preset, " + tex_number(total, 0) + " mm wide).\n";
    tex += "% Preamble: \\usepackage{pgfplots} \\usepgfplotslibrary{groupplots} \\pgfplotsset{compat=1.16}\n";
    tex += "% Use: \\begin{figure} \\centering \\input{fig3.tex} \\caption{...} \\end{figure}\n";
    tex += "% curves.csv is looked for beside the main .tex file; define \\equibalcurves before \\input to change that.\n";
    tex += "\\providecommand{\\equibalcurves}{curves.csv}\n";
    tex += tex_colour("equibalinitial", kInitialColour);
    tex += tex_colour("equibalbalanced", kBalancedColour);
    tex += "\\begin{tikzpicture}\n";
    tex += "\\begin{groupplot}[\n";
    tex += "  group style={group size=3 by 1, horizontal sep=" + tex_number(gap, 0) + "mm},\n";
    tex += "  scale only axis, width=" + tex_number(axis_width, 1) + "mm, height=" + tex_number(axis_height, 1) + "mm,\n";
    tex += "  xmin=0, xmax=360, xtick={0,90,180,270,360},\n";
    tex += "  xlabel={Crank angle $\\varphi$ [$^\\circ$]},\n";
    tex += "  grid=major, major grid style={gray!25, line width=0.3pt}, axis line style={line width=0.5pt},\n";
    tex += "  tick style={line width=0.5pt}, tick align=outside, tick pos=left,\n";
    tex += "  label style={font=\\footnotesize}, tick label style={font=\\scriptsize},\n";
    tex += "  legend style={font=\\footnotesize, draw=gray!50, line width=0.3pt}, legend cell align=left,\n";
    tex += "  table/col sep=comma, table/x=crank_angle_deg, every axis plot/.append style={line width=1pt},\n";
    tex += "  scaled y ticks=false, yticklabel style={/pgf/number format/fixed},\n";
    tex += "]\n";
    struct Panel {
        const char* column;
        const char* ylabel;
        const SeriesSummary& summary;
    };
    const Panel panels[3] = {
        {"torque", "Shaking torque $\\tau_\\mathrm{sh}$ [N\\,m]", solution.summary.torque},
        {"force_x", "Shaking force $F_{\\mathrm{sh},x}$ [N]", solution.summary.force_x},
        {"force_y", "Shaking force $F_{\\mathrm{sh},y}$ [N]", solution.summary.force_y},
    };
    for (int k = 0; k < 3; ++k) {
        const Panel& p = panels[k];
        tex += std::string("\\nextgroupplot[ylabel={") + p.ylabel + "}, title={(" + static_cast<char>('a' + k) +
               ")}, title style={at={(0,1)}, anchor=south west, font=\\footnotesize}" +
               (k == 0 ? ", legend pos=south west" : "") + "]\n";
        tex += std::string("\\addplot[equibalinitial, dashed, dash pattern=on 4pt off 2pt] table[y=") + p.column +
               "_initial]{\\equibalcurves};\n";
        tex += std::string("\\addplot[equibalbalanced] table[y=") + p.column + "_balanced]{\\equibalcurves};\n";
        if (k == 0) tex += "\\legend{initial, balanced}\n";
        tex += "\\node[anchor=north east, font=\\scriptsize, fill=white, inner sep=1.5pt] at (rel axis cs:0.98,0.98) "
               "{peak " + tex_text(change_words(p.summary.peak_change).phrase()) + "};\n";
    }
    tex += "\\end{groupplot}\n";
    tex += "\\end{tikzpicture}\n";
    return tex;
}

}  // namespace equibal::render
