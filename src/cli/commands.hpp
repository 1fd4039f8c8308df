#pragma once
// The work of `equibal solve`, `plot` and `animate` once a solution exists, and the checks each makes before
// the solve: one implementation for the command line (main.cpp) and the Python module (src/python), so that
// both write the same files in the same output transaction (issue 24).
#include <filesystem>
#include <functional>
#include <vector>

#include "cli/command_line.hpp"
#include "core/balance.hpp"
#include "core/solution.hpp"
#include "io/output_transaction.hpp"
#include "io/results.hpp"
#include "render/animation/animation.hpp"

namespace equibal::cli {

// What `equibal solve` writes: results.json and curves.csv; their names, known before the work.
std::vector<io::OutputFile> solve_files(const Solution& solution);
std::vector<std::string> solve_file_names();

// `equibal plot`'s checks before any work (fonts, the folder, the estimate of what it writes), for a
// problem of `states` states.
void check_plot(const PlotOptions& options, int states, const std::filesystem::path& folder);
// Its files: every figure in the formats asked, fig3.tex and curves.csv.
std::vector<io::OutputFile> plot_files(const Solution& solution, const PlotOptions& options);

// `equibal animate`'s checks before any work (fonts, the folder and its frames/, the estimate).
void check_animate(const AnimateOptions& options, int states, const std::filesystem::path& folder);

struct AnimationWritten {
    int frames = 0;
    double seconds = 0.0;  // rendering and encoding
};
// Renders and encodes the animation into `transaction` (frames/ as they come, then the MP4 and the GIF)
// and commits it, with the stale frames of an earlier, longer run removed in the same commit. `started` is
// called once the GL context runs (the command prints which backend), `progress` as frames are made.
AnimationWritten write_animation(io::OutputTransaction& transaction, const Solution& solution,
                                 const AnimateOptions& options,
                                 const std::function<void(const render::FrameRenderer&)>& started = {},
                                 const render::ProgressCallback& progress = {});

// The file's own optimum as a point of the trade-off `front` (equibal sweep's figure marks it): the sweep's
// where the file's nu is one of its values, else solved here.
ParetoPoint file_optimum(const PreparedProblem& prepared, const std::vector<ParetoPoint>& front);

// What `equibal sweep` writes: pareto.csv and the trade-off figure (the file's optimum marked) in every format.
std::vector<std::string> sweep_file_names();
std::vector<io::OutputFile> sweep_files(const std::vector<ParetoPoint>& front, const ParetoPoint& file_optimum,
                                        const std::vector<std::string>& design_names);

// "equibal 0.1.0": the figures' and reports' creator.
std::string creator();

// The input's name in the progress, the summary and the reports: "the paper's case (embedded)" for no file
// (the command line refuses an empty argument, so "" is never given), "standard input" for "-", else the
// file's path as valid UTF-8 whatever its bytes.
std::string source_label(const std::string& file);

}  // namespace equibal::cli
