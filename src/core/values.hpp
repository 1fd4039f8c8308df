#pragma once
// Plain values that the solver computes and the description of a solved problem (solution.hpp) carries:
// no Eigen, no solver types, so that writers and renderers can read them without the solver's headers.
#include <string>
#include <vector>

namespace equibal {

struct Peaks {
    double torque = 0.0, force_x = 0.0, force_y = 0.0;  // of the shaking screw [N m, N, N]
};

// The one rule for rounding, stated once: a value whose magnitude is at most kRoundingFraction of its scale
// (the size such a quantity has in this problem, RoundingScales) is zero to rounding. Its digits come from
// floating-point cancellation, not from the mechanism, and change with every solver change.
inline constexpr double kRoundingFraction = 1e-9;

struct RoundingScales {
    double force = 0.0;   // m L omega^2 [N]
    double torque = 0.0;  // m L^2 omega^2 [N m]
};

// The direction of a change from the initial design to the balanced one.
enum class Trend {
    Fall,       // the balanced value is smaller
    Rise,       // larger (also from zero to rounding to a real value: then percent is NaN)
    Unchanged,  // both zero to rounding, or |percent| < 0.01, which prints as 0.00 %
};

struct Change {
    Trend trend = Trend::Unchanged;
    // 100 (balanced / initial - 1): negative for a fall. 0 when both values are rounding; NaN when only the
    // initial one is (a rise from nothing has no ratio). The reduction the paper prints is -percent.
    double percent = 0.0;
    double reduction() const { return -percent; }
};

// Largest |value| over the states, and the RMS over one turn (each pose once).
struct SeriesStats {
    double peak = 0.0;
    double rms = 0.0;
};

// A series of both designs, summarised: what every table, figure note and sentence prints.
struct SeriesSummary {
    std::string name;  // "torque", "force_x", "force_y", "force", "motor_torque", or a joint's name
    std::string unit;  // "N" or "N m"
    double scale = 0.0;  // the size of such a quantity in this problem [unit] (kRoundingFraction)
    SeriesStats initial, balanced;
    Change peak_change, rms_change;
    bool rounding(double value) const;  // |value| <= kRoundingFraction * scale
};

struct Summary {
    RoundingScales scales;
    SeriesSummary torque, force_x, force_y;  // the shaking screw on the base (Eq. 5)
    SeriesSummary force;                     // its force's magnitude |F_sh|
    SeriesSummary motor_torque;              // the driver's couple on the driven link
    // One per joint of the description, in its order: the magnitude of the force a joint transmits, or the
    // motor's torque.
    std::vector<SeriesSummary> joints;
    double peak_power_initial = 0.0, peak_power_balanced = 0.0;  // max(tau_m omega, 0) [W]
};

// The dimensionless groups of Sec. 3.1 at one state.
struct DimensionlessState {
    // The kinematic groups are the linkage's own (LinkageWords::kinematic_groups). For the slider-crank:
    double Pi1;  // v / (x omega): the slider's velocity along u_AC (four-bar: the rocker's omega_3 / omega)
    double Pi2;  // a / (x omega^2): the slider's acceleration along u_AC (four-bar: alpha_3 / omega^2)
    double Pi3;  // alpha / omega^2: the coupler's angular acceleration
    double Pi4;  // F / (m x omega^2), F = |F_sh| (Eq. 6, force coefficient)
    double Pi5;  // tau / (m x^2 omega^2), tau = tau_sh (Eq. 7, torque coefficient)
};

struct OptimizerReport {
    std::string algorithm;           // NLopt's name of the local algorithm
    std::string status;              // NLopt's result code of the best start, e.g. "NLOPT_XTOL_REACHED"
    int evaluations = 0;             // objective and gradient evaluations, all starts
    int starts = 0;                  // local runs
    double seconds = 0.0;            // wall time of the whole optimisation
    double objective = 0.0;          // f at the reported optimum
    double projected_gradient_norm = 0.0;  // |P(grad f)| in z over the free variables, bounds taken into account
    std::string global;              // why the optimum is global ("certified: ..."), or how it was searched
    int flat_directions = 0;         // > 0: the optimum is one point of a family of equally good designs
};

// One optimum of the force-moment trade-off (equibal sweep).
struct ParetoPoint {
    double nu;
    double objective;
    double rms_force_coefficient, rms_torque_coefficient;  // over the states of Eq. 8
    Change torque_change, force_x_change, force_y_change;  // of the peaks, initial -> this optimum
    Peaks reduction_percent;                               // -percent of each change
    std::vector<double> z;  // the optimum design vector
};

}  // namespace equibal
