#pragma once
// equibal run: the tool's main job. From a mechanism file (or the paper's case) to everything the other
// commands write and the two reports, in stages:
//   read -> solve -> sweep -> figures -> reports -> write, with the animation on its own thread from the
//   solve to the reports (the PDF's key frames and the HTML's video wait for it)
// Each stage makes its files in memory; the last writes them all with one io::write_files call, so that a
// failure in any stage writes nothing and leaves the earlier outputs of the folder as they were.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/mechanism.hpp"
#include "core/solution.hpp"
#include "core/values.hpp"
#include "progress.hpp"

namespace equibal::cli {

struct RunOptions {
    std::string file;  // empty: the paper's case
    std::string out;   // empty: output/<name>/
    std::optional<double> nu;
    std::optional<int> states;
    int nu_steps = 11;
    bool quiet = false;
    bool animation = true;  // --no-animation: the reports without the video and the key frames
    bool frames = false;    // --frames: also every frame as frames/frame_NNNN.png (equibal animate writes them too)
    std::uint64_t max_output = 2'000'000'000;  // --max-output [bytes]: a larger estimate is refused up front
};

// The stages (the names the hook sees).
inline constexpr std::string_view kStages[] = {"read", "solve", "sweep", "figures", "animation", "reports", "write"};

// Called at the start of every stage with its name. Tests make a stage fail by throwing from it.
using StageHook = std::function<void(std::string_view stage)>;

struct RunSummary {
    std::filesystem::path folder;
    std::string name;                // the mechanism's
    std::string source;              // where it came from
    std::vector<std::string> files;  // every file written, in the order written
    std::size_t bytes = 0;
    std::size_t html_bytes = 0, pdf_bytes = 0;
    bool animation = false;  // whether the run made one
    std::vector<StageTime> stages;
    double seconds = 0.0;
    double nu = 0.0;
    int states = 0;
    // The changes of the shaking torque and force peaks, as the reports word them (summary.hpp).
    Change torque_change, force_x_change, force_y_change;
    std::string global;  // the optimiser's certificate
};

// The files a run writes into its folder, known before the work (the frames of --frames aside): the
// folder is checked against them up front (io::check_output_folder).
std::vector<std::string> planned_files(const RunOptions& options);

// A problem solved already (the Python module's Solution.report): the run takes it instead of reading a
// file and balancing; its stages are otherwise the same.
struct SolvedInput {
    Problem problem;
    std::string input_text;  // echoed in the report
    std::string source;      // the input's name in the report and the summary
    Solution solution;
};

// Runs every stage; throws what a stage throws (io::InputError for bad input, io::OutputError when the
// folder cannot be written, anything else for a failure), having written nothing then.
// With `solved`, options.file, nu and states are not used.
RunSummary run(const RunOptions& options, Progress& progress, const StageHook& hook = {},
               const SolvedInput* solved = nullptr);

// The command: progress on stderr, the summary on stdout (with --quiet only the reports' paths).
int run_command(const RunOptions& options);

}  // namespace equibal::cli
