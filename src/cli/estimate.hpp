#pragma once
// What a request will cost, estimated from its sizes before any work (issue 14: a request could silently
// take an hour or write tens of gigabytes). The models are linear in what drives each cost, fitted to
// runs of the paper's case on the 2-core test machine (README "Robustness" gives the measurements): they
// are meant to be right within a factor of two, enough to warn and to refuse.
#include <cstdint>
#include <string>
#include <string_view>

namespace equibal::cli {

struct Estimate {
    double seconds = 0.0;     // wall time on two cores
    double bytes = 0.0;       // written to the output folder
    double peak_bytes = 0.0;  // resident memory at the peak
    std::string what;         // what drives it, for the message ("3600 frames of 7680x4320")

    Estimate operator+(const Estimate& other) const;
};

// solve: results.json and curves.csv (with_files), the solve itself.
Estimate estimate_solve(int states, bool with_files = true);
// sweep: nu_steps solves without their curves.
Estimate estimate_sweep(int states, int nu_steps);
// plot: 11 figures in the formats asked, PNGs at dpi.
Estimate estimate_figures(int states, int dpi, bool pdf, bool svg, bool png);
// animate: frames of width x height, the MP4, the GIF gif_width wide, and the PNG frames when written.
Estimate estimate_animation(int frames, int width, int height, int gif_width, bool png_frames);
// run: everything above with the run's defaults, and the reports.
Estimate estimate_run(int states, int nu_steps, bool animation, bool png_frames);

// Above these an estimate is printed on stderr before the work starts.
inline constexpr double kLongSeconds = 10.0, kLargeBytes = 1e9;

// Prints the estimate on stderr when it is long, large or needs much memory (unless quiet), and refuses
// (io::InputError, naming `options` and --max-output) a request estimated to write more than max_output.
void check_estimate(const Estimate& estimate, std::uint64_t max_output, std::string_view options, bool quiet = false);

// "84 min", "12 s", "0.4 s".
std::string duration_text(double seconds);

}  // namespace equibal::cli
