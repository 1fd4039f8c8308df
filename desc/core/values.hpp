#pragma once
// Plain values that the solver computes and the description of a solved problem (solution.hpp) carries:
// no Eigen, no solver types, so that writers and renderers can read them without the solver's headers.
#include <string>
#include <vector>

namespace equibal {

struct Peaks {
    double torque = 0.0, force_x = 0.0, force_y = 0.0;  // of the shaking screw [N m, N, N]
};

// The dimensionless groups of Sec. 3.1 at one state.
struct DimensionlessState {
    double Pi1;  // v / (x omega): the slider's velocity along u_AC
    double Pi2;  // a / (x omega^2): the slider's acceleration along u_AC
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
    double rms_force_coefficient, rms_torque_coefficient;
    Peaks reduction_percent;
    std::vector<double> z;  // the optimum design vector
};

}  // namespace equibal
