// equibal-bench: the speed of the pieces of `equibal solve` on the paper's case.
#include <benchmark/benchmark.h>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "render/figures.hpp"

using namespace equibal;

namespace {

const PreparedProblem& paper() {
    static const PreparedProblem prepared = prepare(Problem{});
    return prepared;
}

// Eq. 8 over 361 states and its exact gradient, as the optimiser calls it (collapsed quadratic form).
void BM_Objective_Paper(benchmark::State& state) {
    const Problem& problem = paper().problem;
    const ObjectiveForm form = collapse_objective(paper().model, problem.settings.nu, Scales::of(problem.mechanism));
    DesignVector z = problem.design.initial, gradient;
    for (auto _ : state) {
        benchmark::DoNotOptimize(z);
        benchmark::DoNotOptimize(objective(form, problem.mechanism, z, &gradient));
        benchmark::DoNotOptimize(gradient);
    }
}
BENCHMARK(BM_Objective_Paper);

// The same objective the long way: point masses, Eq. 2 and Davies' solve at each of the 361 states.
void BM_Objective_Direct_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    const Mechanism& m = p.problem.mechanism;
    std::vector<Screw> shaking(p.kinematics.size());
    for (auto _ : state) {
        for (int j = 0; j < p.kinematics.size(); ++j)
            shaking[j] = loads_direct(m, state_at(m, p.kinematics, j), p.problem.design.initial).shaking;
        benchmark::DoNotOptimize(
            objective_from_shaking(shaking, p.model.slider_distance, p.problem.settings.nu, Scales::of(m)));
    }
}
BENCHMARK(BM_Objective_Direct_Paper)->Unit(benchmark::kMicrosecond);

void BM_Kinematics_Paper(benchmark::State& state) {
    const Mechanism m;
    for (auto _ : state) benchmark::DoNotOptimize(sweep(m, 361));
}
BENCHMARK(BM_Kinematics_Paper)->Unit(benchmark::kMicrosecond);

// Each link's Eq. 2 regressor at 361 states, summed into the shaking regressor Y, y0.
void BM_ShakingModel_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    for (auto _ : state) benchmark::DoNotOptimize(shaking_model(p.problem.mechanism, p.kinematics));
}
BENCHMARK(BM_ShakingModel_Paper)->Unit(benchmark::kMicrosecond);

// Eq. 8 folded into pi^T H pi + 2 g^T pi + c over the 361 states.
void BM_Collapse_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    for (auto _ : state)
        benchmark::DoNotOptimize(collapse_objective(p.model, p.problem.settings.nu, Scales::of(p.problem.mechanism)));
}
BENCHMARK(BM_Collapse_Paper)->Unit(benchmark::kMicrosecond);

void BM_MultiStart_Paper(benchmark::State& state) {
    const Problem& problem = paper().problem;
    const ObjectiveForm form = collapse_objective(paper().model, problem.settings.nu, Scales::of(problem.mechanism));
    for (auto _ : state) benchmark::DoNotOptimize(optimize(form, problem.mechanism, problem.design));
}
BENCHMARK(BM_MultiStart_Paper)->Unit(benchmark::kMicrosecond);

// The curves `equibal solve` writes: the initial and the balanced design, in one pass over the states.
void BM_Curves_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    const DesignVector balanced = balance(p, p.problem.settings.nu).z_balanced;
    for (auto _ : state) benchmark::DoNotOptimize(curves_at(p, p.problem.design.initial, balanced));
}
BENCHMARK(BM_Curves_Paper)->Unit(benchmark::kMicrosecond);

// Everything `equibal solve` computes for the paper's case, file reading and writing aside: kinematics,
// regressor, collapsed objective, multi-start optimisation, initial and balanced curves.
void BM_Optimize_Paper(benchmark::State& state) {
    const Problem problem;
    for (auto _ : state) benchmark::DoNotOptimize(balance(problem));
}
BENCHMARK(BM_Optimize_Paper)->Unit(benchmark::kMicrosecond);

// What `equibal plot` draws for the paper's case: the ten figures, each as PDF, SVG and PNG (300 dpi), on
// two threads (the argument), the solve aside. The goal: under 1 s with both cores.
void BM_Figures_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    const Solution solution = describe(p, balance(p, p.problem.settings.nu));
    const int threads = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const auto files = render::render_all(render::solution_figures(solution), {}, render::kDefaultDpi, "equibal-bench", threads);
        benchmark::DoNotOptimize(files.data());
    }
}
BENCHMARK(BM_Figures_Paper)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
