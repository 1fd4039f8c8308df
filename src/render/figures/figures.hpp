#pragma once
// The figures of a solved problem (issue 8): the paper's Fig. 3 and the charts a machine-dynamics paper
// needs, each comparing the initial design with the balanced one. They read the description of the solved
// problem (core/solution.hpp) and nothing of the solver.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/solution.hpp"
#include "core/values.hpp"
#include "figure.hpp"
#include "../plot/plot.hpp"
#include "../plot/style.hpp"

namespace equibal::render {

struct FigureOptions {
    SizePreset preset = kDefaultPreset;
    double pose_deg = 60.0;  // the crank angle at which mechanism.* and centre_of_mass.* draw the linkage
};

// Every figure of a solution, in this order: fig3 (three panels in a row), fig3a_torque, fig3b_force_x,
// fig3c_force_y, motor_torque, shaking_force_polar, centre_of_mass, joint_loads, coefficients, mechanism.
// The figures hold copies of the data they draw: they outlive `solution`.
std::vector<Figure> solution_figures(const Solution& solution, const FigureOptions& options = {});
// Their names (the files' stems), known before any solve: the output folder is checked against them before
// the work. tests/test_figures.cpp holds them to what solution_figures and pareto_figure name.
inline const std::vector<std::string_view> kSolutionFigureNames = {
    "fig3",           "fig3a_torque", "fig3b_force_x", "fig3c_force_y", "motor_torque", "shaking_force_polar",
    "centre_of_mass", "joint_loads",  "coefficients",  "mechanism"};
inline constexpr std::string_view kParetoFigureName = "pareto";

// What pareto_figure drew, in points on the page, as it drew it: for tests that read the figure back.
struct ParetoDrawing {
    Frame frame;                   // the axes, mapping data to the page
    std::vector<Rect> markers;     // every marker's box: the sweep's points in order, then the file's
    struct Label {
        std::string text;                 // "ν = 0.5–0.6" (markup)
        std::vector<std::size_t> points;  // the indices in the sweep it names
        Rect box;                         // where its text is
        bool leader = false;              // a line joins it to its point (too far to read as beside it)
    };
    std::vector<Label> labels;
    bool file_in_sweep = false;    // the file's nu is one of the sweep's: that point ringed
    std::size_t file_index = 0;    // then its index in the sweep
    std::string file_legend;       // the legend's words for the file's point
};

// The force-moment trade-off of `equibal sweep`: RMS Pi4 against RMS Pi5 of each optimum, nu beside the
// points. `file_optimum` is the file's own optimum (its nu and RMS coefficients): ringed where its nu is
// one of the sweep's, otherwise drawn as a point of its own. Labels sit off each other and off the
// markers; optima that print alike (both coefficients to the digits Table 4 prints) share one label.
// `drawn`, if given, receives what the figure drew each time it is drawn.
Figure pareto_figure(const std::vector<ParetoPoint>& front, const ParetoPoint& file_optimum,
                     const FigureOptions& options = {}, std::shared_ptr<ParetoDrawing> drawn = nullptr);

// A solved problem's optimum as a point of the trade-off (its nu, objective, RMS coefficients, reductions
// and z), for pareto_figure's `file_optimum`.
ParetoPoint trade_off_point(const Solution& solution);

// One panel of Fig. 3 as a plot, for drawing into any rectangle (e.g. under an animation's frames, with
// x_markers set to the current crank angle). component: 0 shaking torque, 1 force x, 2 force y.
Plot fig3_panel(const Solution& solution, int component);

// fig3 alone (the first of solution_figures): its three panels in a row under one legend, at the preset's
// full text width. fig3_tex draws it to read back where everything went.
Figure fig3_figure(const Solution& solution, const SizePreset& preset = kDefaultPreset);

// The style (label and tick sizes) of a preset.
PlotStyle plot_style(const SizePreset& preset);

// The preset named `name` ("springer", "ieee", "elsevier", "slide"), or nullptr.
const SizePreset* find_preset(std::string_view name);

// fig3.tex: a pgfplots picture of Fig. 3's three panels reading curves.csv, the twin of fig3.pdf: the same
// size, axes where fig3_figure lays them out (read back through a PlotRecorder), the same ranges, ticks and
// tick labels, the shared legend and each panel's notes where the plot layer put them (off the data).
// For a `figure*` of a two-column paper, for users who want LaTeX to typeset the figure.
std::string fig3_tex(const Solution& solution, const SizePreset& preset = kDefaultPreset);

}  // namespace equibal::render
