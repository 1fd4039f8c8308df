#pragma once
// Results out: results.json (everything a report or a plot needs, geometry included), curves.csv and
// pareto.csv (for pgfplots), and a writer that replaces a folder's files only once all of them were written.
// Everything here reads the description of the solved problem (core/solution.hpp), nothing of the solver.
// Numbers are written so that they read back to the same double (shortest round-trip form).
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/mechanism.hpp"
#include "core/solution.hpp"

namespace equibal::io {

// The results could not be written (the folder is a file, no permission, disk full). One line naming the path.
class OutputError : public std::runtime_error {
public:
    explicit OutputError(const std::string& message) : std::runtime_error(message) {}
};

// Each writer checks that every number it writes is finite (NumericError names the first that is not).
// results.json, indented: name, design_variables, nu, states, initial and balanced ({z, objective, peak, rms,
// rms coefficients}), bounds, reduction_percent, no_effect (names), optimizer, mechanism (inputs, units in
// the key names), units, equibal_version, curves (per state: shaking screw, motor torque, Pi4, Pi5, every
// joint's load by name; Pi1..Pi3) and geometry (joint positions, the slide, the links, the point masses and
// the centre of mass of both designs). README "Outputs" documents every key.
std::string results_json(const Solution& solution);

// One row per state: crank angle and the shaking screw and motor torque, initial and balanced.
inline constexpr std::string_view kCurvesHeader =
    "crank_angle_deg,torque_initial,torque_balanced,force_x_initial,force_x_balanced,force_y_initial,"
    "force_y_balanced,motor_torque_initial,motor_torque_balanced";
std::string curves_csv(const Solution& solution);

// One row per nu of the sweep; the design vector's columns are named by `design_names`.
inline constexpr std::string_view kParetoHeader =
    "nu,objective,rms_force_coefficient,rms_torque_coefficient,reduction_torque_percent,"
    "reduction_force_x_percent,reduction_force_y_percent";
std::string pareto_csv(const std::vector<ParetoPoint>& front, const std::vector<std::string>& design_names);

// A written number that is not finite (an input the checks should have refused): a failure, exit 1.
class NumericError : public std::runtime_error {
public:
    explicit NumericError(const std::string& message) : std::runtime_error(message) {}
};

struct OutputFile {
    std::string name;  // a plain file name inside the folder
    std::string content;
};

// Replaces `files` in `folder` as one transaction (io/output_transaction.hpp): on a failure (OutputError)
// every file there is as it was and nothing of the run is left; concurrent runs into one folder leave all
// files of one run. The folder (and its parents) is created here, so call this only once the results exist.
// `stale`: subfolders whose files of an earlier run go in the same commit (OutputTransaction::remove_stale).
struct StaleFiles {
    std::string subfolder;
    std::function<bool(std::string_view file_name)> is_ours;
};
void write_files(const std::filesystem::path& folder, const std::vector<OutputFile>& files,
                 const std::vector<StaleFiles>& stale = {});

// Fails early (OutputError), so that a run does not compute for nothing, when the commit would fail:
// - `folder` exists and is not a folder, is a symlink to nothing, or cannot take a new file (read-only, no
//   permission);
// - a file the command replaces (`files`, names relative to the folder, e.g. "results.json"), or a stale
//   file it removes (a file of a `stale` subfolder that its test accepts), cannot be replaced: a folder is
//   in the way, it is immutable or append-only (chattr +i, +a), or it belongs to another user whom the
//   system protects from this one (fs.protected_hardlinks, a sticky folder);
// - a `stale` subfolder (e.g. frames/) is a symlink or a file.
void check_output_folder(const std::filesystem::path& folder, const std::vector<std::string>& files,
                         const std::vector<StaleFiles>& stale = {});

// output/<name>/, relative to the current directory.
std::filesystem::path default_output_folder(const Problem& problem);

}  // namespace equibal::io
