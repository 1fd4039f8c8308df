#include "optimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <new>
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

// Whether z(i) is a radius: the first variable of a designed link's block.
bool is_radius(const Mechanism& m, int i) {
    const auto links = designed_links(m);
    return std::any_of(links.begin(), links.end(), [i](const DesignedLink& link) { return link.block == i; });
}

// The first `count` primes: one Halton base per free variable, however many there are.
std::vector<int> first_primes(std::size_t count) {
    std::vector<int> primes;
    for (int candidate = 2; primes.size() < count; ++candidate)
        if (std::none_of(primes.begin(), primes.end(), [&](int p) { return candidate % p == 0; })) primes.push_back(candidate);
    return primes;
}

// The NLopt handle, destroyed on every path out of optimize(), exceptions included.
using OptimizerHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)>;

// The optimiser works on the free variables with each radius r replaced by s = r^2. f depends on r only
// through r^2 (pi_3 = m (r^2 + xC^2 + yC^2)), so this is the same problem on a box, without the spurious
// stationary point that r = 0 is in z (df/dr = 2 r df/ds vanishes there whatever df/ds is).
struct Search {
    const ObjectiveForm& form;
    const Mechanism& mechanism;
    nlopt_opt opt;  // stopped when a callback fails
    std::vector<int> free;
    DesignVector z;  // the fixed variables keep their values here
    int evaluations = 0;
    std::exception_ptr error;

    void to_z(const double* w) {
        for (std::size_t k = 0; k < free.size(); ++k)
            z(free[k]) = is_radius(mechanism, free[k]) ? std::sqrt(std::max(w[k], 0.0)) : w[k];
    }
    double to_w(int i, double value) const { return is_radius(mechanism, i) ? value * value : value; }

    static double callback(unsigned n, const double* w, double* grad, void* data) {
        auto* self = static_cast<Search*>(data);
        try {
            ++self->evaluations;
            self->to_z(w);
            InertialParameters dfdpi;
            const double f = self->form(inertial_parameters(self->mechanism, self->z), grad ? &dfdpi : nullptr);
            if (grad) {
                // d pi / d w: d pi / d z with each radius column taken per s = r^2.
                const Eigen::Matrix<double, 6, 6> J =
                    inertial_parameters_jacobian(self->mechanism, self->z, RadiusVariable::Squared);
                for (unsigned k = 0; k < n; ++k) grad[k] = J.col(self->free[k]).dot(dfdpi);
            }
            return f;
        } catch (...) {
            self->error = std::current_exception();
            nlopt_force_stop(self->opt);
            return std::numeric_limits<double>::quiet_NaN();
        }
    }
};

}  // namespace

std::vector<int> variables_without_effect(const ObjectiveForm& form, const Mechanism& m) {
    // Compare the diagonal of H in dimensionless parameters: pi_x, pi_y scaled by m l, pi_3 by m l^2.
    Eigen::Matrix<double, 6, 1> scale;
    for (const DesignedLink& link : designed_links(m))
        scale.segment<3>(link.block) << link.mass * link.length, link.mass * link.length, link.mass * link.length * link.length;
    const Eigen::Matrix<double, 6, 1> influence = form.H.diagonal().cwiseProduct(scale.cwiseAbs2());
    const double tolerance = 1e-12 * influence.maxCoeff();
    auto negligible = [&](int k) { return !(influence(k) > tolerance); };
    std::vector<int> none;
    for (const DesignedLink& link : designed_links(m)) {
        const int block = link.block;
        // z block (r, xC, yC) feeds pi (., ., pi_3), (pi_x, ., pi_3), (., pi_y, pi_3).
        const bool moment_free = negligible(block + 2);
        if (moment_free) none.push_back(block);
        if (moment_free && negligible(block)) none.push_back(block + 1);
        if (moment_free && negligible(block + 1)) none.push_back(block + 2);
    }
    return none;
}

int flat_directions(const ObjectiveForm& form, const Mechanism& m, const DesignSpace& space, const DesignVector& z,
                    const std::vector<int>& free_variables) {
    // The Hessian of f in w = (s = r^2, xC, yC) per link: J^T (2 H) J plus the curvature of pi_3 = m (s + x^2
    // + y^2), 2 m in x and y, times df/dpi_3. Scaled by l^2 for s and l for x, y, so that it is dimensionless.
    InertialParameters dfdpi;
    form(inertial_parameters(m, z), &dfdpi);
    const Eigen::Matrix<double, 6, 6> J = inertial_parameters_jacobian(m, z, RadiusVariable::Squared);
    Eigen::Matrix<double, 6, 6> curvature = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> scale;
    for (const DesignedLink& link : designed_links(m)) {
        const int b = link.block;
        curvature(b + 1, b + 1) = curvature(b + 2, b + 2) = 2 * link.mass * dfdpi(b + 2);
        scale.segment<3>(b) << link.length * link.length, link.length, link.length;
    }
    const Eigen::Matrix<double, 6, 6> hessian =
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

Optimum optimize(const ObjectiveForm& form, const Mechanism& mechanism, const DesignSpace& space,
                 const OptimizeOptions& options) {
    const auto started = std::chrono::steady_clock::now();
    Optimum best{space.initial, std::numeric_limits<double>::infinity(), variables_without_effect(form, mechanism), {}};

    Search search{form, mechanism, nullptr, {}, space.initial, 0, nullptr};
    for (int i = 0; i < kDesignSize; ++i)
        if (std::find(best.no_effect.begin(), best.no_effect.end(), i) == best.no_effect.end() &&
            space.lower(i) < space.upper(i))
            search.free.push_back(i);
    const unsigned n = static_cast<unsigned>(search.free.size());

    std::vector<double> lower(n), upper(n), w(n);
    for (unsigned k = 0; k < n; ++k) {
        lower[k] = search.to_w(search.free[k], space.lower(search.free[k]));
        upper[k] = search.to_w(search.free[k], space.upper(search.free[k]));
    }
    const std::vector<int> primes = first_primes(n);

    if (n > 0) {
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
            nlopt_set_ftol_rel(opt, xtol_rel < 1e-10 ? 1e-15 : 0.0);
        };

        // One local run from `start`; keeps it if it is the best so far.
        std::vector<double> best_w;
        auto run = [&](std::vector<double> start) {
            double f = 0.0;
            const nlopt_result result = nlopt_optimize(opt, start.data(), &f);
            ++best.report.starts;
            if (search.error) std::rethrow_exception(search.error);
            const bool converged = result > 0 || result == NLOPT_ROUNDOFF_LIMITED;
            if (converged && f <= best.objective) {
                best_w = start;
                best.objective = f;
                best.report.status = result_name(result);
            }
            return converged;
        };

        for (unsigned k = 0; k < n; ++k) w[k] = search.to_w(search.free[k], space.initial(search.free[k]));
        set_tolerance(kPolishXtol);
        const bool converged = run(w);
        // With pi = m (xC, yC, t), t = r^2 + xC^2 + yC^2, f is a convex quadratic in (xC, yC, t), and the box
        // is convex in those variables but for r <= upper. Without that bound the problem is convex, so a
        // KKT point at which no radius presses on its upper bound is the minimum of a problem whose feasible
        // set contains ours: the global optimum. Otherwise search the box from more starts.
        auto radius_at_upper_bound = [&] {
            for (unsigned k = 0; k < n; ++k)
                if (is_radius(mechanism, search.free[k]) && w[k] >= upper[k] - 1e-9 * (upper[k] - lower[k])) return true;
            return false;
        };
        w = best_w.empty() ? w : best_w;
        const double f_initial = objective(form, mechanism, space.initial);
        auto is_kkt_point = [&] {
            search.to_z(w.data());
            DesignVector gradient;
            const double f = objective(form, mechanism, search.z, &gradient);
            const double length = mechanism.coupler_length;  // makes the gradient dimensionless
            return projected_gradient_norm(gradient, search.z, space, search.free) * length <= 1e-7 * f;
        };
        // Why the best point so far is the global optimum, or "" if that cannot be shown.
        auto certificate = [&]() -> std::string {
            if (best.objective <= 1e-14 * f_initial) return "certified: f is zero to rounding, and f >= 0";
            if (!radius_at_upper_bound() && is_kkt_point())
                return "certified: KKT point with no radius at its upper bound (convex relaxation)";
            return "";
        };
        best.report.global = converged ? certificate() : "";
        if (best.report.global.empty()) {
            set_tolerance(options.explore_xtol);
            for (int start = 1; start <= options.extra_starts; ++start) {
                // Halton points strictly inside the box.
                for (unsigned k = 0; k < n; ++k) w[k] = lower[k] + (upper[k] - lower[k]) * halton(start, primes[k]);
                run(w);
            }
            set_tolerance(kPolishXtol);
            if (!best_w.empty()) {
                run(best_w);
                w = best_w;
                best.report.global = certificate();
            }
            if (best.report.global.empty())
                best.report.global = "best of " + std::to_string(best.report.starts) + " local runs (not certified)";
        }
        if (!best_w.empty()) {
            search.to_z(best_w.data());
            best.z = search.z;
        }
    } else {
        best.report.global = "certified: no design variable has an effect";
    }
    if (!std::isfinite(best.objective)) {  // nothing to optimise, or no start succeeded: z0 stands
        best.z = space.initial;
        if (best.report.status.empty()) best.report.status = n == 0 ? "no free variables" : "NLOPT_FAILURE";
    }

    DesignVector gradient;
    best.objective = objective(form, mechanism, best.z, &gradient);
    best.report.evaluations = search.evaluations;
    best.report.objective = best.objective;
    best.report.projected_gradient_norm = projected_gradient_norm(gradient, best.z, space, search.free);
    best.report.flat_directions = flat_directions(form, mechanism, space, best.z, search.free);
    best.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return best;
}

}  // namespace equibal
