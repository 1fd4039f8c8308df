#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace equibal {

bool SeriesSummary::rounding(double value) const { return std::abs(value) <= kRoundingFraction * scale; }

SeriesStats stats_of(const std::vector<double>& series) {
    SeriesStats s;
    for (double v : series) s.peak = std::max(s.peak, std::abs(v));
    // Each pose once: the last state repeats the first (0 and 360 degrees).
    const std::size_t poses = series.size() > 1 ? series.size() - 1 : series.size();
    double sum = 0.0;
    for (std::size_t j = 0; j < poses; ++j) sum += series[j] * series[j];
    s.rms = poses == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(poses));
    return s;
}

RoundingScales rounding_scales(double total_mass, double longest_link, double omega) {
    const double force = total_mass * longest_link * omega * omega;
    return {force, force * longest_link};
}

Change change_of(double initial, double balanced, double scale) {
    const double limit = kRoundingFraction * scale;
    const bool initial_rounding = std::abs(initial) <= limit, balanced_rounding = std::abs(balanced) <= limit;
    if (initial_rounding && balanced_rounding) return {Trend::Unchanged, 0.0};
    if (initial_rounding) return {Trend::Rise, std::numeric_limits<double>::quiet_NaN()};
    double percent = 100.0 * (balanced / initial - 1.0);
    // A fall to a value that is not exactly zero is less than 100 %, even where the double rounds it to
    // -100 (a balanced torque of 1e-15 N m): keep it below, so that it never prints as 100 %.
    if (percent <= -100.0 && balanced != 0.0) percent = std::nextafter(-100.0, 0.0);
    // Below 0.01 % a change prints as 0.00 % (two decimals, truncated): call it what it prints as.
    if (std::abs(percent) < 0.01) return {Trend::Unchanged, percent};
    return {percent < 0.0 ? Trend::Fall : Trend::Rise, percent};
}

SeriesSummary summarize(std::string name, std::string unit, double scale, const std::vector<double>& initial,
                        const std::vector<double>& balanced) {
    SeriesSummary s;
    s.name = std::move(name);
    s.unit = std::move(unit);
    s.scale = scale;
    s.initial = stats_of(initial);
    s.balanced = stats_of(balanced);
    s.peak_change = change_of(s.initial.peak, s.balanced.peak, scale);
    s.rms_change = change_of(s.initial.rms, s.balanced.rms, scale);
    return s;
}

double peak_delivered_power(const std::vector<double>& motor_torque, double omega) {
    double power = 0.0;
    for (double tau : motor_torque) power = std::max(power, tau * omega);
    return power;
}

}  // namespace equibal
