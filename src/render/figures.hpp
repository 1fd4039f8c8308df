#pragma once
// The figures of a solved problem (issue 8): the paper's Fig. 3 and the charts a machine-dynamics paper
// needs, each comparing the initial design with the balanced one. They read the description of the solved
// problem (core/solution.hpp) and nothing of the solver.
#include <string>
#include <vector>

#include "core/solution.hpp"
#include "core/values.hpp"
#include "figure.hpp"
#include "plot.hpp"
#include "style.hpp"

namespace equibal::render {

struct FigureOptions {
    SizePreset preset = kDefaultPreset;
    double pose_deg = 60.0;  // the crank angle at which mechanism.* and centre_of_mass.* draw the linkage
};

// Every figure of a solution, in this order: fig3 (three panels in a row), fig3a_torque, fig3b_force_x,
// fig3c_force_y, motor_torque, shaking_force_polar, centre_of_mass, joint_loads, coefficients, mechanism.
// The figures hold copies of the data they draw: they outlive `solution`.
std::vector<Figure> solution_figures(const Solution& solution, const FigureOptions& options = {});

// The force-moment trade-off of `equibal sweep`: RMS Pi4 against RMS Pi5, nu along the curve, the
// file's nu (`highlighted_nu`) ringed.
Figure pareto_figure(const std::vector<ParetoPoint>& front, double highlighted_nu, const FigureOptions& options = {});

// One panel of Fig. 3 as a plot, for drawing into any rectangle (e.g. under an animation's frames, with
// x_markers set to the current crank angle). component: 0 shaking torque, 1 force x, 2 force y.
Plot fig3_panel(const Solution& solution, int component);

// The style (label and tick sizes) of a preset.
PlotStyle plot_style(const SizePreset& preset);

// The preset named `name` ("springer", "ieee", "elsevier", "slide"), or nullptr.
const SizePreset* find_preset(std::string_view name);

// fig3.tex: a pgfplots picture of Fig. 3's three panels reading curves.csv from the same folder, at the
// preset's full text width, for users who want LaTeX to typeset the figure.
std::string fig3_tex(const Solution& solution, const SizePreset& preset = kDefaultPreset);

}  // namespace equibal::render
