#pragma once
// Peak, RMS and change of every series of a solved problem, computed once, here (docs/design.md, "One
// summary"). describe() fills Solution::summary with these functions; every writer and renderer reads the
// summary and none recomputes a peak, an RMS or a percentage. The pareto front's peak changes
// (balance.cpp) come from the same change_of(), so the two agree to the last bit.
#include <vector>

#include "values.hpp"

namespace equibal {

// Largest |value| over the states, and the RMS over one turn, each pose once: the states run from 0 to
// 360 degrees, so the last state is the pose of the first and is left out (a single state is its own RMS).
SeriesStats stats_of(const std::vector<double>& series);

// The scales below which a value is rounding (kRoundingFraction): m L omega^2 for a force and
// m L^2 omega^2 for a moment, with m the total moving mass and L the longest link [m].
RoundingScales rounding_scales(double total_mass, double longest_link, double omega);

// The change initial -> balanced of one value whose size in the problem is `scale` (see Change).
Change change_of(double initial, double balanced, double scale);

// One series' summary: both designs' stats and the changes of peak and RMS.
SeriesSummary summarize(std::string name, std::string unit, double scale, const std::vector<double>& initial,
                        const std::vector<double>& balanced);

// The largest power the driver delivers to the mechanism over the turn, max(tau_m omega, 0) [W]: the
// power it must be able to give, not max |tau_m| omega (the negative part is power taken back).
double peak_delivered_power(const std::vector<double>& motor_torque, double omega);

}  // namespace equibal
