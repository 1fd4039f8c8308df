#pragma once
// Mechanism files in: TOML -> equibal::Problem. Every check on user input lives here, so that core/ can
// assume a valid Problem (it asserts, it does not validate) and main only has to print one line.
//
// The format (the key names are the interface; examples/paper.toml is the paper's case):
//
//   name = "paper"                       # optional, default: the file's stem; becomes the output folder
//   [mechanism]
//   crank_length = 0.25                  # required, in [1e-9, 1e9] m and >= 1e-6 coupler_length
//   coupler_length = 0.4                 # required, in [1e-9, 1e9] m, >= (crank_length + offset of the slide
//                                        #   line from O) + kDeadPointMargin coupler_length
//   crank_pivot = [0.0, 0.0]             # optional, default [0, 0] [m], |x| <= 1e6 coupler_length
//   slider_line_point = [0.0, 0.0]       # optional, default [0, 0] [m], |x| <= 1e6 coupler_length
//   slider_line_direction = [1.0, 0.0]   # optional, default [1, 0], any non-zero length
//   speed_rpm = 500.0                    # required, in [1e-9, 1e9] (the crank turns counter-clockwise) [rpm]
//   triangle_orientation_deg = 0.0       # optional, default 0, in [-360, 360] [deg]
//   [mass]                               # [kg]
//   crank = 1.64346901                   # required, in [1e-20, 1e20]
//   coupler = 2.51946901                 # required, in [1e-20, 1e20]
//   slider = 0.0                         # optional, default 0, 0 or in [1e-20, 1e20]
//   [design]                             # z = [r1, xC1, yC1, r2, xC2, yC2] [m], exactly 6 numbers each,
//                                        #   each within 1e9 coupler lengths of 0
//   initial = [...]                      # required, within [lower, upper]
//   lower = [...]                        # required, lower <= upper, radii (r1, r2) >= 0
//   upper = [...]                        # required
//   [balancing]                          # optional
//   nu = 0.5                             # optional, default 0.5, in [0, 1]
//   states = 361                         # optional, default 361, an integer in [3, kMaxStates]
//
// A four-bar (mechanism.linkage = "four_bar"; "slider_crank" is the default) has these [mechanism] keys:
//
//   linkage = "four_bar"
//   crank_pivot = [0.0, 0.0]             # optional, default [0, 0]: O [m]
//   rocker_pivot = [0.3, 0.0]            # optional, default [0.3, 0]: D [m], |OD| >= 1e-6 coupler_length
//   crank_length = 0.08                  # required: l1 = |OB| [m], in [1e-9, 1e9]
//   coupler_length = 0.28                # required: l2 = |BC| [m], in [1e-9, 1e9]
//   rocker_length = 0.2                  # required: l3 = |DC| [m], in [1e-9, 1e9]; the crank must turn fully,
//                                        #   at least kToggleMargin (l2 + l3) away from the toggle
//   assembly = "open"                    # optional, default "open" (C left of the line B -> D), or "crossed"
//   speed_rpm, triangle_orientation_deg  # as above
//   [mass] crank, coupler, rocker        # each required, in [1e-20, 1e20] [kg]
//   [design]                             # z = [r1, xC1, yC1, r2, xC2, yC2, r3, xC3, yC3]: 9 numbers each;
//                                        #   frames crank O -> B, coupler B -> C, rocker D -> C
//
// Any planar linkage (mechanism.linkage = "planar"; README "Any planar linkage"): [mechanism] has speed_rpm,
// driver, ground, triangle_orientation_deg and the table [mechanism.points] (name = [x, y] at one pose);
// [[link]] tables (name, points, mass), [[slide]] tables (block, along, line), [design] with 3 numbers per
// link of two or more points, and [balancing].reference_length (two point names). Refused, one line each:
// a point in no link and not on the ground, a name naming nothing or repeated, a one-point link that is no
// block, a driver not pivoted at a ground point, mobility other than one, constraints redundant or
// inconsistent at the pose, a block off its line, a line through coincident points, a lock or a toggle within
// the turn (kPlanarToggleMargin), more than kMaxDesignedLinks designed or kMaxMovingBodies moving links.
//
// Integers are accepted wherever a number is expected; NaN and infinities never are.
#include <cstddef>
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
inline constexpr std::size_t kMaxFileBytes = 1 << 20;  // 1 MiB: a mechanism file is a few KB; refused beyond
inline constexpr std::size_t kMaxNameBytes = 255;      // the longest file name of Linux file systems
// The smallest accepted l2 - (l1 + e), in coupler lengths: closer to the dead point the loads lose digits.
inline constexpr double kDeadPointMargin = 1e-8;
// The four-bar's: the smallest accepted distance of |D - B| from its toggle values l2 + l3 and |l2 - l3|
// over the turn, in units of l2 + l3 (core/mechanism.hpp toggle_margin).
inline constexpr double kToggleMargin = 1e-6;

// The paper's case whatever the file's name or the triangles' orientation (which changes no result): then
// the report shows the paper's reported values beside ours.
bool is_paper_case(const Problem& problem);

// Parses and validates a mechanism file held in memory (at most kMaxFileBytes). `source` names it in
// messages (usually its path, escaped there); without a `name` key the problem is named after the stem of
// `source` (or `fallback_name`), or "mechanism" where that stem cannot name a folder.
Problem parse_problem(std::string_view toml_text, const std::string& source);
Problem parse_problem(std::string_view toml_text, const std::string& source, const std::string& fallback_name);

// Reads and parses a mechanism file, at most kMaxFileBytes of it (refused beyond, before parsing); "-" reads
// standard input (named "stdin" without a `name` key). A missing, unreadable or empty-named file is an
// InputError too, with the system's reason (no such file, permission denied, ...).
Problem read_problem(const std::filesystem::path& path);
// The same, giving in `text` the very bytes it parsed (read once: a FIFO, a process substitution or standard
// input cannot be read again), for the report's echo of the input.
Problem read_problem(const std::filesystem::path& path, std::string* text);

// The paper's case (examples/paper.toml, embedded in the binary): the default when no file is given.
Problem paper_problem();

// Command-line overrides of [balancing], checked like the file's values; messages name --nu / --states.
void apply_overrides(Problem& problem, std::optional<double> nu, std::optional<int> states);

// The number of nu values of a Pareto sweep (--nu-steps): an integer in [2, kMaxNuSteps].
void check_nu_steps(int nu_steps);

// Whether `name` can be used as the output folder's name: one plain path component, so that
// output/<name>/ never escapes output/ (not empty, not "." or "..", no slash or backslash, no control
// characters), valid UTF-8 (results.json holds it) and at most kMaxNameBytes bytes.
bool is_plain_file_name(std::string_view name);

}  // namespace equibal::io
