#include "optimize.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>

#include <Eigen/Eigenvalues>

#include <nlopt.h>

namespace equibal {

namespace {

// Preconditioned truncated Newton: on this problem the fewest evaluations and the smallest final projected
// gradient among NLopt's bound-constrained gradient methods (L-BFGS, SLSQP, MMA, CCSAQ, VAR2 tried).
constexpr nlopt_algorithm kLocalAlgorithm = NLOPT_LD_TNEWTON_PRECOND_RESTART;

std::string result_name(nlopt_result r) {
    switch (r) {
        case NLOPT_SUCCESS: return "NLOPT_SUCCESS";
        case NLOPT_STOPVAL_REACHED: return "NLOPT_STOPVAL_REACHED";
        case NLOPT_FTOL_REACHED: return "NLOPT_FTOL_REACHED";
        case NLOPT_XTOL_REACHED: return "NLOPT_XTOL_REACHED";
        case NLOPT_MAXEVAL_REACHED: return "NLOPT_MAXEVAL_REACHED";
        case NLOPT_MAXTIME_REACHED: return "NLOPT_MAXTIME_REACHED";
        case NLOPT_FAILURE: return "NLOPT_FAILURE";
        case NLOPT_INVALID_ARGS: return "NLOPT_INVALID_ARGS";
        case NLOPT_OUT_OF_MEMORY: return "NLOPT_OUT_OF_MEMORY";
        case NLOPT_ROUNDOFF_LIMITED: return "NLOPT_ROUNDOFF_LIMITED";
        case NLOPT_FORCED_STOP: return "NLOPT_FORCED_STOP";
        default: return "NLOPT_UNKNOWN";
    }
}

// Index k of the Halton sequence in a prime base: deterministic, well spread starts.
double halton(int k, int base) {
    double f = 1.0, value = 0.0;
    for (int i = k; i > 0; i /= base) {
        f /= base;
        value += f * (i % base);
    }
    return value;
}

constexpr double kPolishXtol = 1e-14;

// A number in a report line, to 3 significant digits.
std::string fmt_number(const std::string& text, double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return text + buffer;
}

// Whether z(i) is a radius: the first variable of a designed body's block.
bool is_radius(const LinkageModel& m, int i) {
    return m.design[static_cast<std::size_t>(i)].quantity == DesignVariable::Quantity::Radius;
}

// The first `count` primes: one Halton base per free variable, however many there are.
std::vector<int> first_primes(std::size_t count) {
    std::vector<int> primes;
    for (int candidate = 2; primes.size() < count; ++candidate)
        if (std::none_of(primes.begin(), primes.end(), [&](int p) { return candidate % p == 0; })) primes.push_back(candidate);
    return primes;
}

// At most kMaxDesignSize free variables: Eigen's fixed-capacity types, no allocation in the Newton polish.
using SmallMatrix = DesignMatrix;
using SmallVector = DesignVector;

// The NLopt handle, destroyed on every path out of optimize(), exceptions included.
using OptimizerHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)>;

// The optimiser works on the free variables in dimensionless form, w = (s / L^2, xC / L, yC / L) per link,
// L the coupler length, and on f / F, F = f(z0) (f itself is dimensionless, Eq. 8, but its size is the
// mechanism's). Scaling every length by k, or every mass, leaves this problem the same to rounding, so the
// tolerances below mean the same on every mechanism. Each radius r is replaced by s = r^2: f depends on r
// only through r^2 (pi_3 = m (r^2 + xC^2 + yC^2)), so this is the same problem on a box, without the
// spurious stationary point that r = 0 is in z (df/dr = 2 r df/ds vanishes there whatever df/ds is).
struct Search {
    const ObjectiveForm& form;
    const LinkageModel& model;
    double length;           // L [m]
    double objective_scale;  // F
    std::vector<int> free;   // indices in z of the free variables
    std::vector<char> radius;  // per free variable: whether it is a radius
    nlopt_opt opt = nullptr;   // stopped when a callback fails
    DesignVector z;            // the fixed variables keep their values here
    int evaluations = 0;
    std::exception_ptr error;
    // The best point NLopt evaluated: whatever a run ends with, nothing better is lost.
    std::vector<double> best_w;
    double best_value = std::numeric_limits<double>::infinity();

    // dz/dw for free variable k is L (or d r/d s L^2 for a radius, taken through the Jacobian in s).
    double unit(std::size_t k) const { return radius[k] ? length * length : length; }

    void to_z(const double* w) {
        for (std::size_t k = 0; k < free.size(); ++k)
            z(free[k]) = radius[k] ? length * std::sqrt(std::max(w[k], 0.0)) : length * w[k];
    }
    double to_w(std::size_t k, double value) const {
        const double scaled = value / length;
        return radius[k] ? scaled * scaled : scaled;
    }

    // f / F at w and, where asked, its gradient in w.
    double evaluate(const double* w, double* grad) {
        to_z(w);
        InertialParameters dfdpi;
        const double f = form(inertial_parameters(model, z), grad ? &dfdpi : nullptr) / objective_scale;
        if (grad) {
            // d pi / d w: d pi / d z with each radius column taken per s = r^2, times dz/dw.
            const DesignMatrix J = inertial_parameters_jacobian(model, z, RadiusVariable::Squared);
            for (std::size_t k = 0; k < free.size(); ++k)
                grad[k] = J.col(free[k]).dot(dfdpi) * unit(k) / objective_scale;
        }
        return f;
    }

    // f / F, its gradient and its Hessian in w: J^T (2 H) J plus the curvature of pi_3 = m (s + xC^2 + yC^2),
    // 2 m in xC and yC, times df/dpi_3, each scaled by dz/dw.
    double evaluate(const double* w, SmallVector& gradient, SmallMatrix& hessian) {
        const std::size_t n = free.size();
        gradient.resize(static_cast<Eigen::Index>(n));
        hessian.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
        to_z(w);
        InertialParameters dfdpi;
        const double f = form(inertial_parameters(model, z), &dfdpi) / objective_scale;
        const DesignMatrix J = inertial_parameters_jacobian(model, z, RadiusVariable::Squared);
        DesignMatrix full = J.transpose() * (2.0 * form.H) * J;
        for (const BodyModel& body : model.bodies) {
            if (!body.designed()) continue;
            const int b = body.design_block;
            full(b + 1, b + 1) += 2.0 * body.mass * dfdpi(b + 2);
            full(b + 2, b + 2) += 2.0 * body.mass * dfdpi(b + 2);
        }
        for (std::size_t a = 0; a < n; ++a) {
            const auto i = static_cast<Eigen::Index>(a);
            gradient(i) = J.col(free[a]).dot(dfdpi) * unit(a) / objective_scale;
            for (std::size_t b = 0; b < n; ++b)
                hessian(i, static_cast<Eigen::Index>(b)) = full(free[a], free[b]) * unit(a) * unit(b) / objective_scale;
        }
        return f;
    }

    // NLopt's truncated Newton (Luksan's PNET) also stops once its gradient is below an absolute 1e-8 (TOLG,
    // fixed inside NLopt); it sees kNloptScale f / F, so that this stop lies at rounding (1e-14 of f(z0) per
    // coupler length) and not at 1e-8, where the optimum would be known to 1e-8 coupler lengths only.
    static constexpr double kNloptScale = 1e6;

    static double callback(unsigned n, const double* w, double* grad, void* data) {
        auto* self = static_cast<Search*>(data);
        try {
            ++self->evaluations;
            const double f = self->evaluate(w, grad);
            if (f < self->best_value) {
                self->best_value = f;
                self->best_w.assign(w, w + n);
            }
            if (grad)
                for (unsigned k = 0; k < n; ++k) grad[k] *= kNloptScale;
            return kNloptScale * f;
        } catch (...) {
            self->error = std::current_exception();
            nlopt_force_stop(self->opt);
            return std::numeric_limits<double>::quiet_NaN();
        }
    }
};

// The largest projected gradient of f / F in w that still counts as a KKT point: an absolute test, since
// both f / F and w are dimensionless (a relative one, against f at the point, let a huge f pass with a huge
// gradient). Newton's polish ends the paper's case near 1e-17, in every unit of length; rounding in the
// gradient is about 1e-16.
constexpr double kKktTolerance = 1e-10;

// Whether w is on a bound, in the same dimensionless terms: within 1e-12 of a coupler length (of its square
// for s), or of the bound's own size where that is larger.
bool on_bound(double w, double bound) { return std::abs(w - bound) <= 1e-12 * std::max(1.0, std::abs(bound)); }

// The rounding of f / F in the quadratic form's evaluation (its terms are of the order of f(z0) / F = 1).
constexpr double kRoundingOfF = 1e-13;
// The polish stops at this projected gradient of f / F per coupler length: a few times its rounding.
constexpr double kPolishedGradient = 1e-15;


// Projected Newton in w from `w`, with the exact Hessian: quadratic convergence to rounding wherever the
// local run stopped (a truncated Newton step short of it, an NLOPT_FAILURE far from it), and the same steps
// in every unit, since Newton's method does not depend on the scale of its variables. The free set is
// the variables not held by a bound their gradient pushes against; on it the Newton direction uses the
// Hessian's eigenvalues in absolute value (a descent direction where f is not convex in w), and a flat
// direction (an eigenvalue below 1e-12 of the largest: a family of equal optima) is not moved along.
// Each step is projected on the box and halved until f decreases. Returns the number of steps taken.
int polish(Search& search, const std::vector<double>& lower, const std::vector<double>& upper, std::vector<double>& w,
           double& f) {
    const std::size_t n = w.size();
    auto projected_norm = [&](const std::vector<double>& at, const double* gradient) {
        double sum = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            double g = gradient[k];
            if ((on_bound(at[k], lower[k]) && g > 0.0) || (on_bound(at[k], upper[k]) && g < 0.0)) g = 0.0;
            sum += g * g;
        }
        return std::sqrt(sum);
    };
    SmallVector gradient;
    SmallMatrix hessian;
    f = search.evaluate(w.data(), gradient, hessian);
    std::vector<double> trial(n), trial_gradient(n);
    int steps = 0;
    for (; steps < 50; ++steps) {
        const double norm = projected_norm(w, gradient.data());
        if (!(norm > kPolishedGradient)) break;
        // The Newton system on the free variables: a held one gets a unit row and column and a zero gradient,
        // so that it does not move.
        using Square = DesignMatrix;
        const auto size = static_cast<Eigen::Index>(n);
        Square system = Square::Identity(size, size);
        DesignVector g = DesignVector::Zero(size);
        std::array<bool, kMaxDesignSize> moving{};
        for (std::size_t k = 0; k < n; ++k) {
            const auto i = static_cast<Eigen::Index>(k);
            const bool held = (on_bound(w[k], lower[k]) && gradient(i) >= 0.0) ||
                              (on_bound(w[k], upper[k]) && gradient(i) <= 0.0);
            moving[k] = !held;
        }
        const double largest_diagonal = hessian.diagonal().cwiseAbs().maxCoeff();
        for (std::size_t a = 0; a < n; ++a) {
            if (!moving[a]) continue;
            g(static_cast<Eigen::Index>(a)) = gradient(static_cast<Eigen::Index>(a));
            for (std::size_t b = 0; b < n; ++b)
                if (moving[b])
                    system(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
                        hessian(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) / largest_diagonal;
        }
        // Where the Hessian is clearly positive definite (the usual case near an optimum), its LDL^T; else its
        // eigenvalues in absolute value, with flat directions (below 1e-12 of the largest) left alone.
        DesignVector direction;
        const Eigen::LDLT<Square> ldlt(system);
        const auto pivots = ldlt.vectorD();
        if (ldlt.info() == Eigen::Success && pivots.minCoeff() > 1e-10 * pivots.maxCoeff()) {
            direction = -ldlt.solve(g) / largest_diagonal;
        } else {
            const Eigen::SelfAdjointEigenSolver<Square> eigen(system);
            const auto& lambda = eigen.eigenvalues();
            const double largest = lambda.cwiseAbs().maxCoeff();
            DesignVector coefficients = eigen.eigenvectors().transpose() * g;
            for (Eigen::Index a = 0; a < size; ++a)
                coefficients(a) = std::abs(lambda(a)) > 1e-12 * largest ? -coefficients(a) / std::abs(lambda(a)) : 0.0;
            direction = eigen.eigenvectors() * coefficients / largest_diagonal;
        }
        if (!(direction.dot(g) < 0.0)) direction = -g / largest_diagonal;  // steepest descent instead

        bool accepted = false;
        double step = 1.0;
        for (int halving = 0; halving < 40 && !accepted; ++halving, step *= 0.5) {
            for (std::size_t k = 0; k < n; ++k)
                trial[k] = moving[k] ? std::clamp(w[k] + step * direction(static_cast<Eigen::Index>(k)), lower[k],
                                                  upper[k])
                                     : w[k];
            const double trial_f = search.evaluate(trial.data(), trial_gradient.data());
            ++search.evaluations;
            // Near the optimum the decrease of f (|g|^2 / lambda) sinks below the rounding of f itself; there
            // a full step that does not raise f beyond that rounding and halves the gradient is progress too.
            accepted = trial_f < f || (halving == 0 && trial_f <= f + kRoundingOfF &&
                                       projected_norm(trial, trial_gradient.data()) < 0.5 * norm);
        }
        if (!accepted) break;  // at rounding: no step along the direction lowers f
        w = trial;
        f = search.evaluate(w.data(), gradient, hessian);
    }
    return steps;
}

}  // namespace

std::vector<int> variables_without_effect(const ObjectiveForm& form, const LinkageModel& m) {
    // Compare the diagonal of H in dimensionless parameters: pi_x, pi_y scaled by m l, pi_3 by m l^2.
    DesignVector scale(m.design_size());
    for (const BodyModel& body : m.bodies)
        if (body.designed())
            scale.segment<3>(body.design_block) << body.mass * body.length, body.mass * body.length,
                body.mass * body.length * body.length;
    const DesignVector influence = form.H.diagonal().cwiseProduct(scale.cwiseAbs2());
    const double tolerance = 1e-12 * influence.maxCoeff();
    auto negligible = [&](int k) { return !(influence(k) > tolerance); };
    std::vector<int> none;
    for (const BodyModel& body : m.bodies) {
        if (!body.designed()) continue;
        const int block = body.design_block;
        // z block (r, xC, yC) feeds pi (., ., pi_3), (pi_x, ., pi_3), (., pi_y, pi_3).
        const bool moment_free = negligible(block + 2);
        if (moment_free) none.push_back(block);
        if (moment_free && negligible(block)) none.push_back(block + 1);
        if (moment_free && negligible(block + 1)) none.push_back(block + 2);
    }
    return none;
}

int flat_directions(const ObjectiveForm& form, const LinkageModel& m, const DesignSpace& space, const DesignVector& z,
                    const std::vector<int>& free_variables) {
    // The Hessian of f in w = (s = r^2, xC, yC) per link: J^T (2 H) J plus the curvature of pi_3 = m (s + x^2
    // + y^2), 2 m in x and y, times df/dpi_3. Scaled by l^2 for s and l for x, y, so that it is dimensionless.
    InertialParameters dfdpi;
    form(inertial_parameters(m, z), &dfdpi);
    const DesignMatrix J = inertial_parameters_jacobian(m, z, RadiusVariable::Squared);
    const auto size = z.size();
    DesignMatrix curvature = DesignMatrix::Zero(size, size);
    DesignVector scale(size);
    for (const BodyModel& body : m.bodies) {
        if (!body.designed()) continue;
        const int b = body.design_block;
        curvature(b + 1, b + 1) = curvature(b + 2, b + 2) = 2 * body.mass * dfdpi(b + 2);
        scale.segment<3>(b) << body.length * body.length, body.length, body.length;
    }
    const DesignMatrix hessian =
        scale.asDiagonal() * (J.transpose() * (2.0 * form.H) * J + curvature) * scale.asDiagonal();

    std::vector<int> inside;  // the free variables strictly inside their bounds
    for (int i : free_variables) {
        const double margin = 1e-9 * (space.upper(i) - space.lower(i));
        if (z(i) > space.lower(i) + margin && z(i) < space.upper(i) - margin) inside.push_back(i);
    }
    if (inside.empty()) return 0;
    Eigen::MatrixXd reduced(inside.size(), inside.size());
    for (std::size_t a = 0; a < inside.size(); ++a)
        for (std::size_t b = 0; b < inside.size(); ++b) reduced(a, b) = hessian(inside[a], inside[b]);
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(reduced).eigenvalues();
    const double largest = eigenvalues.cwiseAbs().maxCoeff();
    return static_cast<int>((eigenvalues.array() <= 1e-9 * largest).count());
}

double projected_gradient_norm(const DesignVector& gradient, const DesignVector& z, const DesignSpace& space,
                               const std::vector<int>& free_variables) {
    double sum = 0.0;
    for (int i : free_variables) {
        const double span = space.upper(i) - space.lower(i);
        const bool at_lower = z(i) <= space.lower(i) + 1e-12 * span;
        const bool at_upper = z(i) >= space.upper(i) - 1e-12 * span;
        double g = gradient(i);
        if ((at_lower && g > 0.0) || (at_upper && g < 0.0)) g = 0.0;
        sum += g * g;
    }
    return std::sqrt(sum);
}

Optimum optimize(const ObjectiveForm& form, const LinkageModel& model, const DesignSpace& space,
                 const OptimizeOptions& options) {
    const auto started = std::chrono::steady_clock::now();
    const double f_initial = objective(form, model, space.initial);
    if (!std::isfinite(f_initial))  // the input checks keep every accepted mechanism away from this
        throw std::runtime_error("the objective (Eq. 8) at the initial design is not finite: " +
                                 std::to_string(f_initial));
    Optimum best{space.initial, f_initial, variables_without_effect(form, model), {}};
    best.report.status = "z0";

    const double length = model.design_length;
    // f >= 0; with f(z0) = 0 z0 is optimal already, and any positive scale serves.
    Search search{form,    model,     length, f_initial > 0.0 ? f_initial : 1.0,
                  {},      {},        nullptr, space.initial,
                  0,       nullptr,   {},      std::numeric_limits<double>::infinity()};
    int fixed_by_bounds = 0;
    if (space.initial.size() != model.design_size() || space.lower.size() != model.design_size() ||
        space.upper.size() != model.design_size())
        throw std::invalid_argument("the design space has " + std::to_string(space.initial.size()) +
                                    " variables; the linkage has " + std::to_string(model.design_size()));
    for (int i = 0; i < model.design_size(); ++i) {
        const bool no_effect = std::find(best.no_effect.begin(), best.no_effect.end(), i) != best.no_effect.end();
        if (no_effect) continue;
        if (!(space.lower(i) < space.upper(i))) {
            ++fixed_by_bounds;
            continue;
        }
        search.free.push_back(i);
        search.radius.push_back(is_radius(model, i));
    }
    const unsigned n = static_cast<unsigned>(search.free.size());

    std::vector<double> lower(n), upper(n), w0(n);
    for (unsigned k = 0; k < n; ++k) {
        lower[k] = search.to_w(k, space.lower(search.free[k]));
        upper[k] = search.to_w(k, space.upper(search.free[k]));
        w0[k] = std::clamp(search.to_w(k, space.initial(search.free[k])), lower[k], upper[k]);
    }

    // The free variables on which a certificate fails, named for the report.
    auto radius_at_upper_bound = [&](const std::vector<double>& w) -> std::string {
        for (unsigned k = 0; k < n; ++k)
            if (search.radius[k] && on_bound(w[k], upper[k]))
                return model.design[static_cast<std::size_t>(search.free[k])].name;
        return "";
    };
    // |P grad (f / F)| in w: components pushing against an active bound are dropped.
    auto scaled_projected_gradient = [&](const std::vector<double>& w) {
        std::vector<double> gradient(n);
        search.evaluate(w.data(), gradient.data());
        double sum = 0.0;
        for (unsigned k = 0; k < n; ++k) {
            double g = gradient[k];
            if ((on_bound(w[k], lower[k]) && g > 0.0) || (on_bound(w[k], upper[k]) && g < 0.0)) g = 0.0;
            sum += g * g;
        }
        return std::sqrt(sum);
    };
    // Why the best point is the global optimum ("certified: ..."), or why that cannot be shown ("" and `why`).
    std::string why_not;
    auto certificate = [&](const std::vector<double>& w, double f_scaled) -> std::string {
        if (f_scaled <= 1e-14) return "certified: f is zero to rounding, and f >= 0";
        // With pi = m (xC, yC, t), t = r^2 + xC^2 + yC^2, f is a convex quadratic in (xC, yC, t), and the box
        // is convex in those variables but for r <= upper. Without that bound the problem is convex, so a
        // KKT point at which no radius presses on its upper bound is the minimum of a problem whose feasible
        // set contains ours: the global optimum.
        if (const std::string r = radius_at_upper_bound(w); !r.empty()) {
            why_not = r + " is at its upper bound, where the convex relaxation does not hold";
            return "";
        }
        const double g = scaled_projected_gradient(w);
        if (!(g <= kKktTolerance)) {
            why_not = fmt_number("the projected gradient of f / f(z0) per " + model.design_length_name + " is ", g) +
                      fmt_number(", above ", kKktTolerance);
            return "";
        }
        return fmt_number("certified: KKT point (projected gradient ", g) +
               " of f / f(z0) per " + model.design_length_name + ") with no radius at its upper bound (convex relaxation)";
    };

    if (n == 0) {
        best.report.status = "no free variables";
        const bool every_bound_closed = (space.lower.array() == space.upper.array()).all();
        best.report.global = every_bound_closed
                                 ? "certified: lower = upper for every design variable, so z0 is the only design"
                             : fixed_by_bounds == 0 ? "certified: no design variable has an effect"
                                                    : "certified: every design variable with an effect has lower = "
                                                      "upper, so z0 is the only design that matters";
    } else if (f_initial == 0.0) {
        best.report.global = "certified: f is zero at z0, and f >= 0";
    } else {
        const OptimizerHandle handle(nlopt_create(kLocalAlgorithm, n), &nlopt_destroy);
        if (!handle) throw std::bad_alloc();
        nlopt_opt opt = handle.get();
        search.opt = opt;
        nlopt_set_lower_bounds(opt, lower.data());
        nlopt_set_upper_bounds(opt, upper.data());
        nlopt_set_min_objective(opt, &Search::callback, &search);
        nlopt_set_maxeval(opt, 5000);
        best.report.algorithm = nlopt_algorithm_name(kLocalAlgorithm);
        auto set_tolerance = [&](double xtol_rel) {
            nlopt_set_xtol_rel(opt, xtol_rel);
            nlopt_set_xtol_abs1(opt, xtol_rel * 1e-3);  // in coupler lengths: for variables whose optimum is 0
            nlopt_set_ftol_rel(opt, xtol_rel < 1e-10 ? 1e-15 : 0.0);
        };

        // The best point of all runs is search.best_w, whatever each run returned; z0 counts as evaluated.
        search.best_w = w0;
        search.best_value = 1.0;  // f(z0) / F
        std::string status_of_best = "z0";
        auto run = [&](std::vector<double> start) {
            const double before = search.best_value;
            double f = 0.0;
            const nlopt_result result = nlopt_optimize(opt, start.data(), &f);
            ++best.report.starts;
            if (search.error) std::rethrow_exception(search.error);
            if (search.best_value < before || status_of_best == "z0") status_of_best = result_name(result);
            return result;
        };

        // Newton from the best point so far, to rounding; kept where f is lower or the same to rounding.
        auto polish_best = [&] {
            std::vector<double> w = search.best_w;
            double f = search.best_value;
            polish(search, lower, upper, w, f);
            if (f <= search.best_value + kRoundingOfF) {  // the same f to rounding, and a smaller gradient
                search.best_value = f;
                search.best_w = w;
            }
        };

        set_tolerance(kPolishXtol);
        run(w0);
        polish_best();
        best.report.global = certificate(search.best_w, search.best_value);
        if (best.report.global.empty()) {
            const std::vector<int> primes = first_primes(n);
            set_tolerance(options.explore_xtol);
            for (int start = 1; start <= options.extra_starts; ++start) {
                // Halton points strictly inside the box.
                std::vector<double> w(n);
                for (unsigned k = 0; k < n; ++k) w[k] = lower[k] + (upper[k] - lower[k]) * halton(start, primes[k]);
                run(w);
            }
            set_tolerance(kPolishXtol);
            run(search.best_w);
            polish_best();
            best.report.global = certificate(search.best_w, search.best_value);
            if (best.report.global.empty())
                best.report.global =
                    "best of " + std::to_string(best.report.starts) + " local runs (not certified: " + why_not + ")";
        }
        best.report.status = status_of_best;
        if (search.best_value < 1.0) {  // never worse than z0: z0 stays unless something beat it
            search.to_z(search.best_w.data());
            best.z = search.z;
        }
    }

    DesignVector gradient;
    best.objective = objective(form, model, best.z, &gradient);
    if (!(best.objective <= f_initial)) {  // rounding of w -> z: z0 itself is then the better answer
        best.z = space.initial;
        best.objective = objective(form, model, best.z, &gradient);
    }
    best.report.evaluations = search.evaluations;
    best.report.objective = best.objective;
    best.report.projected_gradient_norm = projected_gradient_norm(gradient, best.z, space, search.free);
    best.report.flat_directions = flat_directions(form, model, space, best.z, search.free);
    best.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return best;
}

}  // namespace equibal
