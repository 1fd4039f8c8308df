#include "estimate.hpp"

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include "cli/options.hpp"
#include "io/mechanism_file.hpp"

namespace equibal::cli {

namespace {

// Measured 2026-12-16 on the paper's case (README "Robustness", with the commands):
//   solve --states 20000: results.json 2525 B and curves.csv 174 B a state; 2.7 s, 232 MB
//   run --no-animation: 5.85 MB at 361 states, 80.7 MB at 20000 (4035 B a state); 0.9 s + 0.22 ms a state;
//     85 MB + 8 kB a state
//   animate (72 frames of 1280x720): PNGs 0.106 B a pixel, MP4 13 kB a frame, GIF 0.035 B a GIF pixel;
//     about 50 ms of CPU a frame at 720p (render 8, PNG 15, MP4 15, GIF 12), 0.5 s of setup; 230 MB
//   plot --format png: 1.0 MB at 300 dpi, 4.4 MB at 900; 0.8 s and 80 MB at 300 dpi, 4.1 s and 360 MB at 900
constexpr double kPixels720p = 1280.0 * 720.0, kGifPixels = 640.0 * 360.0;

}  // namespace

Estimate Estimate::operator+(const Estimate& o) const {
    Estimate sum;
    sum.seconds = seconds + o.seconds;
    sum.bytes = bytes + o.bytes;
    sum.peak_bytes = std::max(peak_bytes, o.peak_bytes);
    sum.what = what.empty() ? o.what : o.what.empty() ? what : what + ", " + o.what;
    return sum;
}

Estimate estimate_solve(int states, bool with_files) {
    Estimate e;
    e.seconds = 0.05 + 1.35e-4 * states;
    e.bytes = with_files ? 2700.0 * states : 0.0;
    e.peak_bytes = 20e6 + 11e3 * states;
    e.what = fmt::format("{} states", states);
    return e;
}

// Each value of nu collapses Eq. 8 over the states and solves both designs' curves at every state: the
// time is the states times the steps. Measured 2026-12-21 on examples/four_bar.toml (CPU time, user + sys;
// the machine's load was 10 to 14, so wall times were 3 to 14 times longer): --states 100000 took 5.5 s at
// 101 steps and 54 s at 1001; at 361 states 0.23 s and 0.38 s. The Pareto figure labels at most a dozen
// optima, so it adds about a tenth of a millisecond a step; pareto.csv is 271 B a step, pareto.svg 390 B
// and pareto.pdf 28 B a step over about 150 kB of figures.
Estimate estimate_sweep(int states, int nu_steps) {
    Estimate e;
    e.seconds = 0.3 + 5e-6 * states + nu_steps * (1e-4 + 5.4e-7 * static_cast<double>(states));
    e.bytes = 150e3 + 690.0 * nu_steps;
    e.peak_bytes = 55e6 + 900.0 * states;
    e.what = fmt::format("{} values of nu", nu_steps);
    return e;
}

Estimate estimate_figures(int states, int dpi, bool pdf, bool svg, bool png) {
    Estimate e;
    const double scale = (dpi / 300.0) * (dpi / 300.0);
    e.seconds = 0.3 + (png ? 0.45 * scale : 0.0) + 2e-5 * states;
    // The vector formats grow with the curves' points: about 1 kB a state over all figures, each.
    e.bytes = (pdf ? 0.6e6 + 800.0 * states : 0.0) + (svg ? 0.8e6 + 1100.0 * states : 0.0) +
              (png ? 1.0e6 * std::max(1.0, 0.5 * scale) : 0.0);
    e.peak_bytes = 50e6 + (png ? 32e6 * scale : 0.0) + 3e3 * states;
    e.what = png ? fmt::format("PNGs at {} dpi", dpi) : std::string();
    return e;
}

Estimate estimate_animation(int frames, int width, int height, int gif_width, bool png_frames) {
    Estimate e;
    const double pixels = static_cast<double>(width) * height;
    const double gif_pixels = static_cast<double>(gif_width) * (static_cast<double>(height) * gif_width / width);
    const double cpu = frames * (0.038 * pixels / kPixels720p + 0.012 * gif_pixels / kGifPixels) +
                       16 * 0.009 * pixels / kPixels720p;  // the GIF palette's sample
    e.seconds = 0.5 + cpu / 1.6;                            // four threads on two cores
    e.bytes = frames * ((png_frames ? 0.106 * pixels : 0.0) + 13e3 * pixels / kPixels720p + 0.035 * gif_pixels);
    e.peak_bytes = 120e6 + 120.0 * pixels;
    e.what = fmt::format("{} frames of {}x{}", frames, width, height);
    return e;
}

Estimate estimate_run(int states, int nu_steps, bool animation, bool png_frames) {
    Estimate e;
    e.seconds = 0.9 + 2.2e-4 * states;
    e.bytes = 4.4e6 + 4035.0 * states;
    e.peak_bytes = 85e6 + 8e3 * states;
    e.what = fmt::format("{} states", states);
    Estimate sweep = estimate_sweep(states, nu_steps);
    sweep.seconds -= 0.3;  // its setup is in the run's
    e = e + sweep;
    if (animation) {
        Estimate a = estimate_animation(72, 1280, 720, 640, png_frames);
        a.what.clear();
        // Alongside the rest: only what exceeds the others' time adds to the run's.
        const double alongside = std::max(0.0, a.seconds - e.seconds);
        a.seconds = alongside;
        a.bytes += 1.3e6;  // the MP4 and the poster again, in report.html
        e = e + a;
    }
    return e;
}

std::string duration_text(double seconds) {
    if (seconds >= 3600.0) return fmt::format("{:.1f} h", seconds / 3600.0);
    if (seconds >= 120.0) return fmt::format("{:.0f} min", seconds / 60.0);
    if (seconds >= 10.0) return fmt::format("{:.0f} s", seconds);
    return fmt::format("{:.1f} s", seconds);
}

void check_estimate(const Estimate& e, std::uint64_t max_output, std::string_view options, bool quiet) {
    const auto bytes = static_cast<std::uint64_t>(std::max(0.0, e.bytes));
    if (e.bytes > static_cast<double>(max_output))
        throw io::InputError(fmt::format(
            "--max-output: this request ({}) is estimated to write {}, above the limit of {}; lower {}, or raise "
            "--max-output",
            e.what, size_text(bytes), size_text(max_output), options));
    if (quiet) return;
    if (e.seconds > kLongSeconds || e.bytes > kLargeBytes || e.peak_bytes > kLargeBytes) {
        std::fprintf(stderr, "%s",
                     fmt::format("equibal: estimate: {}: about {}, {} written, {} of memory at the peak\n", e.what,
                                 duration_text(e.seconds), size_text(bytes),
                                 size_text(static_cast<std::uint64_t>(e.peak_bytes)))
                         .c_str());
        std::fflush(stderr);
    }
}

}  // namespace equibal::cli
