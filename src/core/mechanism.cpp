#include "mechanism.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace equibal {

double Mechanism::omega() const { return speed_rpm * 2.0 * std::numbers::pi / 60.0; }

double Mechanism::total_mass() const {
    if (is_planar()) return planar().total_mass();
    if (is_four_bar()) {
        const FourBar& f = four_bar();
        return f.crank_mass + f.coupler_mass + f.rocker_mass;
    }
    const SliderCrank& s = slider_crank();
    return s.crank_mass + s.coupler_mass + s.slider_mass;
}

int design_size(const Mechanism& mechanism) {
    if (mechanism.is_planar()) return 3 * mechanism.planar().designed_links();
    return mechanism.is_four_bar() ? 9 : 6;
}

std::string design_variable_name(int i) {
    static constexpr const char* kSymbols[] = {"r", "xC", "yC"};
    return kSymbols[i % 3] + std::to_string(i / 3 + 1);
}

std::vector<std::string> design_variable_names(const Mechanism& mechanism) {
    std::vector<std::string> names;
    for (int i = 0; i < design_size(mechanism); ++i) names.push_back(design_variable_name(i));
    return names;
}

Vector2d SliderCrank::slide_unit() const { return slider_line_direction.normalized(); }

namespace {

// The range of |D - B| over the turn and the range in which the dyad closes.
struct Ranges {
    double reach_low, reach_high;  // |l0 - l1|, l0 + l1
    double close_low, close_high;  // |l2 - l3|, l2 + l3
    // How far apart two ends may be and still be one value to rounding: each length is a decimal of the
    // file held to half an ulp, l0 = |D - O| loses an ulp of the pivots' coordinates, and each end is one
    // sum or difference more. Eight ulps of everything that enters them covers all of that (issue 21: l0 =
    // 0.7, l1 = 0.1, l2 = 0.5, l3 = 0.3 gave l0 + l1 one ulp below l2 + l3 and passed for a crank that turns).
    double rounding;
};
Ranges ranges_of(const FourBar& f) {
    const double l0 = f.ground_length();
    const double scale = f.crank_pivot.cwiseAbs().sum() + f.rocker_pivot.cwiseAbs().sum() + l0 + f.crank_length +
                         f.coupler_length + f.rocker_length;
    return {std::abs(l0 - f.crank_length), l0 + f.crank_length, std::abs(f.coupler_length - f.rocker_length),
            f.coupler_length + f.rocker_length, 8.0 * std::numeric_limits<double>::epsilon() * scale};
}

}  // namespace

double toggle_margin(const FourBar& f) {
    const Ranges r = ranges_of(f);
    return std::min(r.reach_low - r.close_low, r.close_high - r.reach_high) / r.close_high;
}

FourBarMobility mobility(const FourBar& f) {
    const Ranges r = ranges_of(f);
    if (r.reach_low > r.close_low + r.rounding && r.reach_high < r.close_high - r.rounding)
        return FourBarMobility::CrankTurns;
    // Grashof's sum s + l against p + q, to the same rounding. An end of |D - B|'s range that meets an end of
    // the dyad's to rounding is a sum of two lengths equal to the sum of the other two, and then s + l = p + q.
    double lengths[] = {f.ground_length(), f.crank_length, f.coupler_length, f.rocker_length};
    std::sort(std::begin(lengths), std::end(lengths));
    const double s_plus_l = lengths[0] + lengths[3], p_plus_q = lengths[1] + lengths[2];
    if (s_plus_l > p_plus_q + r.rounding) return FourBarMobility::NonGrashof;
    if (s_plus_l >= p_plus_q - r.rounding) return FourBarMobility::ChangePoint;
    return FourBarMobility::CrankRocks;
}

}  // namespace equibal
