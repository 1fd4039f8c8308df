#pragma once
// Eq. 8 minimised within the box of Table 2 with NLopt and Newton, exact derivatives, and a multi-start.
#include <string>
#include <vector>

#include "mechanism.hpp"
#include "model.hpp"
#include "objective.hpp"
#include "values.hpp"

namespace equibal {

struct Optimum {
    DesignVector z;
    double objective;
    std::vector<int> no_effect;  // indices of z without effect on f; kept at their initial values
    OptimizerReport report;
};

// The design variables on which f does not depend at all: their inertial parameters have a zero column in
// the collapsed quadratic form (at constant crank speed the crank's radius r1; with nu = 0 every radius).
std::vector<int> variables_without_effect(const ObjectiveForm& form, const LinkageModel& model);

// In dimensionless variables (each radius as s = r^2, lengths in coupler lengths, f over f(z0)): the run from
// z0, then a projected Newton polish with the exact Hessian, to rounding. Only when the result cannot be
// certified global (a radius at its upper bound) do quasi-random starts explore the box, each to a loose
// tolerance, and the best is polished to rounding. The result is the best design evaluated, never worse than
// z0; report.global says why it is the global optimum ("certified: ...") or why that cannot be shown.
struct OptimizeOptions {
    int extra_starts = 12;       // quasi-random starts besides z0, when they are needed
    double explore_xtol = 1e-4;  // relative step tolerance of those starts
};

Optimum optimize(const ObjectiveForm& form, const LinkageModel& model, const DesignSpace& space,
                 const OptimizeOptions& options = {});

// The number of independent directions, among the free variables strictly inside their bounds, along which
// f is flat to second order at z (Hessian eigenvalues below 1e-9 of the largest): the optimum is then one
// point of a family of equally good designs, as every r1 is at constant crank speed.
int flat_directions(const ObjectiveForm& form, const LinkageModel& model, const DesignSpace& space,
                    const DesignVector& z, const std::vector<int>& free_variables);

// The norm of the gradient projected on the box: components pushing against an active bound are dropped.
double projected_gradient_norm(const DesignVector& gradient, const DesignVector& z, const DesignSpace& space,
                               const std::vector<int>& free_variables);

}  // namespace equibal
