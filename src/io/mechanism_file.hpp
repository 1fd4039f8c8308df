#pragma once
// Mechanism files in: TOML -> equibal::Problem. Every check on user input lives here, so that core/ can
// assume a valid Problem (it asserts, it does not validate) and main only has to print one line.
//
// The format (the key names are the interface; examples/paper.toml is the paper's case):
//
//   name = "paper"                       # optional, default: the file's stem; becomes the output folder
//   [mechanism]
//   crank_length = 0.25                  # required, > 0 [m]
//   coupler_length = 0.4                 # required, > crank_length + offset of the slide line from O [m]
//   crank_pivot = [0.0, 0.0]             # optional, default [0, 0] [m]
//   slider_line_point = [0.0, 0.0]       # optional, default [0, 0] [m]
//   slider_line_direction = [1.0, 0.0]   # optional, default [1, 0], any non-zero length
//   speed_rpm = 500.0                    # required, > 0 (the crank turns counter-clockwise) [rpm]
//   triangle_orientation_deg = 0.0       # optional, default 0 [deg]
//   [mass]                               # [kg]
//   crank = 1.64346901                   # required, > 0
//   coupler = 2.51946901                 # required, > 0
//   slider = 0.0                         # optional, default 0, >= 0
//   [design]                             # z = [r1, xC1, yC1, r2, xC2, yC2] [m], exactly 6 numbers each
//   initial = [...]                      # required, within [lower, upper]
//   lower = [...]                        # required, lower <= upper, radii (r1, r2) >= 0
//   upper = [...]                        # required
//   [balancing]                          # optional
//   nu = 0.5                             # optional, default 0.5, in [0, 1]
//   states = 361                         # optional, default 361, an integer in [3, kMaxStates]
//
// Integers are accepted wherever a number is expected; NaN and infinities never are.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/mechanism.hpp"

namespace equibal::io {

// Bad user input. The message is one line naming the file (with the line where known), the key and the
// problem, e.g. "examples/bad.toml:9: mass.crank: must be a positive number, got -1".
class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

inline constexpr int kMaxStates = 100'000;  // 0.0036 deg steps; beyond, a typo (and results.json of GBs)
inline constexpr int kMaxNuSteps = 1001;

// Parses and validates a mechanism file held in memory. `source` names it in messages (usually its
// path); without a `name` key the problem is named after the stem of `source`.
Problem parse_problem(std::string_view toml_text, const std::string& source);

// Reads and parses a mechanism file; a missing or unreadable file is an InputError too.
Problem read_problem(const std::filesystem::path& path);

// The paper's case (examples/paper.toml, embedded in the binary): the default when no file is given.
Problem paper_problem();

// Command-line overrides of [balancing], checked like the file's values; messages name --nu / --states.
void apply_overrides(Problem& problem, std::optional<double> nu, std::optional<int> states);

// The number of nu values of a Pareto sweep (--nu-steps): an integer in [2, kMaxNuSteps].
void check_nu_steps(int nu_steps);

// Whether `name` can be used as the output folder's name: one plain path component, so that
// output/<name>/ never escapes output/ (not empty, not "." or "..", no slash or backslash, no control
// characters).
bool is_plain_file_name(std::string_view name);

}  // namespace equibal::io
