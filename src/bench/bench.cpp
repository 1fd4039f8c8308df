// equibal-bench: the speed of the pieces of `equibal solve` on the paper's case.
#include <benchmark/benchmark.h>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "render/figures/figures.hpp"

using namespace equibal;

namespace {

const PreparedProblem& paper() {
    static const PreparedProblem prepared = prepare(Problem{});
    return prepared;
}

// Eq. 8 over 361 states and its exact gradient, as the optimiser calls it (collapsed quadratic form).
void BM_Objective_Paper(benchmark::State& state) {
    const Problem& problem = paper().problem;
    const ObjectiveForm form = collapse_objective(paper().regressor, problem.settings.nu, Scales::of(paper().linkage));
    DesignVector z = problem.design.initial, gradient;
    for (auto _ : state) {
        benchmark::DoNotOptimize(z);
        benchmark::DoNotOptimize(objective(form, paper().linkage, z, &gradient));
        benchmark::DoNotOptimize(gradient);
    }
}
BENCHMARK(BM_Objective_Paper);

// The same objective the long way: point masses, Eq. 2 and Davies' solve at each of the 361 states.
void BM_Objective_Direct_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    std::vector<Screw> shaking(p.kinematics.size());
    for (auto _ : state) {
        for (int j = 0; j < p.kinematics.size(); ++j)
            shaking[j] = loads_direct(p.linkage, p.kinematics, j, p.problem.design.initial).shaking;
        benchmark::DoNotOptimize(objective_from_shaking(shaking, p.kinematics.characteristic_length,
                                                        p.problem.settings.nu, Scales::of(p.linkage)));
    }
}
BENCHMARK(BM_Objective_Direct_Paper)->Unit(benchmark::kMicrosecond);

void BM_Kinematics_Paper(benchmark::State& state) {
    const LinkageModel m = linkage_model(Mechanism{});
    for (auto _ : state) benchmark::DoNotOptimize(kinematics(m, 361));
}
BENCHMARK(BM_Kinematics_Paper)->Unit(benchmark::kMicrosecond);

// Each link's Eq. 2 regressor at 361 states, summed into the shaking regressor Y, y0.
void BM_ShakingModel_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    for (auto _ : state) benchmark::DoNotOptimize(shaking_model(p.linkage, p.kinematics));
}
BENCHMARK(BM_ShakingModel_Paper)->Unit(benchmark::kMicrosecond);

// Eq. 8 folded into pi^T H pi + 2 g^T pi + c over the 361 states.
void BM_Collapse_Paper(benchmark::State& state) {
    const PreparedProblem& p = paper();
    for (auto _ : state)
        benchmark::DoNotOptimize(collapse_objective(p.regressor, p.problem.settings.nu, Scales::of(p.linkage)));
}
BENCHMARK(BM_Collapse_Paper)->Unit(benchmark::kMicrosecond);

void BM_MultiStart_Paper(benchmark::State& state) {
    const Problem& problem = paper().problem;
    const ObjectiveForm form = collapse_objective(paper().regressor, problem.settings.nu, Scales::of(paper().linkage));
    for (auto _ : state) benchmark::DoNotOptimize(optimize(form, paper().linkage, problem.design));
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

// The same for examples/four_bar.toml: three designed links, nine design variables, four revolute joints.
void BM_Optimize_FourBar(benchmark::State& state) {
    const Problem problem = io::read_problem(EQUIBAL_SOURCE_DIR "/examples/four_bar.toml");
    for (auto _ : state) benchmark::DoNotOptimize(balance(problem));
}
BENCHMARK(BM_Optimize_FourBar)->Unit(benchmark::kMicrosecond);

// examples/stephenson_six_bar.toml (issue 23): five designed links, fifteen design variables, seven revolute
// joints, by the planar path. Its kinematics and shaking model (the generic Newton sweep, the regressor),
// then everything `equibal solve` computes, beside BM_Optimize_Paper.
void BM_KinematicsShakingModel_SixBar(benchmark::State& state) {
    const Problem problem = io::read_problem(EQUIBAL_SOURCE_DIR "/examples/stephenson_six_bar.toml");
    const LinkageModel m = linkage_model(problem.mechanism);
    for (auto _ : state) {
        const KinematicData data = kinematics(m, problem.settings.states);
        benchmark::DoNotOptimize(shaking_model(m, data));
    }
}
BENCHMARK(BM_KinematicsShakingModel_SixBar)->Unit(benchmark::kMicrosecond);

void BM_Optimize_SixBar(benchmark::State& state) {
    const Problem problem = io::read_problem(EQUIBAL_SOURCE_DIR "/examples/stephenson_six_bar.toml");
    for (auto _ : state) benchmark::DoNotOptimize(balance(problem));
}
BENCHMARK(BM_Optimize_SixBar)->Unit(benchmark::kMicrosecond);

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

// ---------------------------------------------------------------------------------------------------------
// The animation (equibal animate): one frame's parts, each encoder, and the whole default run.
#include <sys/resource.h>

#include "core/describe.hpp"
#include "render/animation/animation.hpp"
#include "render/animation/animation_encoders.hpp"
#include "render/animation/gl/shape_renderer.hpp"

namespace {

const Solution& paper_solution() {
    static const Solution solution = [] {
        const PreparedProblem& p = paper();
        return describe(p, balance(p, p.problem.settings.nu));
    }();
    return solution;
}

constexpr int kFrames = 72, kWidth = 1280, kHeight = 720;

render::FrameSettings frame_settings(render::gl::Antialiasing antialiasing = render::gl::Antialiasing::analytic) {
    render::FrameSettings settings;
    settings.antialiasing = antialiasing;
    return settings;  // 72 frames of 1280 x 720, backend auto (EGL here)
}

// The GL part of a frame (both mechanisms, drawn and read back), with analytic edges or with 4x MSAA
// (per-sample shading of hard edges, resolved by a blit): the two ways to smooth the edges.
void BM_AnimationFrame_GL(benchmark::State& state) {
    const bool msaa = state.range(0) == 1;
    render::FrameRenderer renderer(paper_solution(), frame_settings(msaa ? render::gl::Antialiasing::msaa4
                                                                          : render::gl::Antialiasing::analytic));
    std::vector<std::uint32_t> pixels(static_cast<std::size_t>(kWidth * kHeight));
    int k = 0;
    for (auto _ : state) {
        renderer.render_mechanism(k++ % kFrames, pixels.data());
        benchmark::ClobberMemory();
    }
    state.SetLabel(msaa ? "msaa4" : "analytic");
}
BENCHMARK(BM_AnimationFrame_GL)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// An empty 1280 x 720 frame, cleared and read back, single-sampled or 4x multisampled: the difference is
// what the MSAA resolve (a blit) costs by itself, whatever is drawn.
void BM_EmptyFrame_GL(benchmark::State& state) {
    const bool msaa = state.range(0) == 1;
    const auto context = render::gl::open_context(render::gl::Backend::automatic).context;
    render::gl::ShapeRenderer renderer(*context, kWidth, kHeight,
                                       msaa ? render::gl::Antialiasing::msaa4 : render::gl::Antialiasing::analytic);
    std::vector<std::uint32_t> pixels(static_cast<std::size_t>(kWidth * kHeight));
    for (auto _ : state) {
        renderer.render({}, {1, 1, 1, 1}, pixels.data());
        benchmark::ClobberMemory();
    }
    state.SetLabel(msaa ? "msaa4" : "analytic");
}
BENCHMARK(BM_EmptyFrame_GL)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// A whole frame: the GL part, then the overlay, the crank angle, the loads and the strip's cursor.
void BM_AnimationFrame(benchmark::State& state) {
    render::FrameRenderer renderer(paper_solution(), frame_settings());
    std::vector<std::uint32_t> pixels(static_cast<std::size_t>(kWidth * kHeight));
    int k = 0;
    for (auto _ : state) {
        renderer.render(k++ % kFrames, pixels.data());
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_AnimationFrame)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// The 72 frames, rendered once for the encoder rows.
const std::vector<std::vector<std::uint32_t>>& paper_frames() {
    static const std::vector<std::vector<std::uint32_t>> frames = [] {
        render::FrameRenderer renderer(paper_solution(), frame_settings());
        std::vector<std::vector<std::uint32_t>> all(kFrames, std::vector<std::uint32_t>(kWidth * kHeight));
        for (int k = 0; k < kFrames; ++k) renderer.render(k, all[static_cast<std::size_t>(k)].data());
        return all;
    }();
    return frames;
}

void BM_EncodePng_Frame(benchmark::State& state) {
    const auto& frames = paper_frames();
    std::size_t k = 0, bytes = 0;
    for (auto _ : state) bytes = render::encode_png({frames[k++ % kFrames].data(), kWidth, kHeight}).size();
    state.counters["kB"] = static_cast<double>(bytes) / 1000;
}
BENCHMARK(BM_EncodePng_Frame)->Unit(benchmark::kMillisecond);

void BM_EncodeMp4_72(benchmark::State& state) {
    const auto& frames = paper_frames();
    std::size_t bytes = 0;
    for (auto _ : state) {
        render::Mp4Encoder encoder(kWidth, kHeight, 24.0);
        for (const auto& f : frames) encoder.add({f.data(), kWidth, kHeight});
        bytes = encoder.finish().size();
    }
    state.counters["kB"] = static_cast<double>(bytes) / 1000;
}
BENCHMARK(BM_EncodeMp4_72)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_EncodeGif_72(benchmark::State& state) {
    const auto& frames = paper_frames();
    std::size_t bytes = 0;
    for (auto _ : state) {
        render::GifEncoder encoder(kWidth, kHeight, 24.0, 640);
        for (const auto& f : frames) encoder.add({f.data(), kWidth, kHeight});
        bytes = encoder.finish().size();
    }
    state.counters["kB"] = static_cast<double>(bytes) / 1000;
}
BENCHMARK(BM_EncodeGif_72)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// The default `equibal animate` of the paper's case, solving and file writing aside: the GL context and
// the frames' background, 72 frames rendered and streamed to the PNG, MP4 and GIF encoders on their
// threads. One iteration per process, so that peak_MB (the process's peak resident memory) is one run's:
// run this row alone (--benchmark_filter=BM_Animation_Paper), several times for a median.
void BM_Animation_Paper(benchmark::State& state) {
    for (auto _ : state) {
        render::FrameRenderer renderer(paper_solution(), frame_settings());
        benchmark::DoNotOptimize(render::render_animation(renderer, render::EncoderSettings{}));
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    state.counters["peak_MB"] = static_cast<double>(usage.ru_maxrss) / 1024;
}
BENCHMARK(BM_Animation_Paper)->Unit(benchmark::kMillisecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
