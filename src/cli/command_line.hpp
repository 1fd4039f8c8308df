#pragma once
// The command line of every command, parsed into typed, checked options before any work (issue 14): each
// value goes through one of the strict parsers of options.hpp, so that a bad or empty argument is one line
// and exit 2 whatever the command. A library function, so that tests can parse generated command lines
// in-process (tests/test_options.cpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/run.hpp"
#include "render/figures/figure.hpp"
#include "render/figures/figures.hpp"
#include "render/animation/gl/context.hpp"

namespace equibal::cli {

// --max-output's default: a request estimated to write more is refused with the options to change.
inline constexpr std::uint64_t kDefaultMaxOutput = 2'000'000'000;  // [bytes]

inline constexpr int kMinDpi = 36, kMaxDpi = 2400;  // beyond 2400 dpi a 174 mm figure is a 16000-pixel PNG
inline constexpr int kMaxFrames = 3600;
inline constexpr int kMinSide = 64, kMaxWidth = 7680, kMaxHeight = 4320;
inline constexpr double kMinFps = 1.0, kMaxFps = 120.0;
inline constexpr int kMinGifWidth = 16;
inline constexpr long long kMinGifHeight = 16;

struct SolveOptions {
    std::string file;  // empty: the paper's case
    std::string out;   // empty: output/<name>/
    std::optional<double> nu;
    std::optional<int> states;
    std::uint64_t max_output = kDefaultMaxOutput;
};

struct SweepOptions {
    std::string file;
    std::string out;
    std::optional<int> states;
    int nu_steps = 11;
    std::uint64_t max_output = kDefaultMaxOutput;
};

struct PlotOptions {
    std::string file;
    std::string out;
    const render::SizePreset* preset = &render::kDefaultPreset;
    render::Formats formats;
    int dpi = render::kDefaultDpi;
    double pose_deg = 60.0;
    std::uint64_t max_output = kDefaultMaxOutput;
};

struct AnimateOptions {
    std::string file;
    std::string out;
    std::optional<double> nu;
    std::optional<int> states;
    int frames = 72;
    int width = 1280, height = 720;
    double fps = 24.0;
    int gif_width = 640;
    render::gl::Backend backend = render::gl::Backend::automatic;
    std::string gl = "auto";  // as given, for messages
    bool quiet = false;
    std::uint64_t max_output = kDefaultMaxOutput;
};

struct CommandLine {
    enum class Command { none, run, solve, sweep, plot, animate };
    Command command = Command::none;  // none: --help or --version was printed; exit with exit_code
    int exit_code = 0;
    RunOptions run;
    SolveOptions solve;
    SweepOptions sweep;
    PlotOptions plot;
    AnimateOptions animate;
};

// Parses argv (argv[0] is the program). io::InputError (one line naming the option) for anything bad; --help
// and --version print their text on stdout and return Command::none.
CommandLine parse_command_line(int argc, const char* const* argv);

}  // namespace equibal::cli
