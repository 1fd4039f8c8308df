// libFuzzer target: the command line of every command (cli::parse_command_line), beside the file parser's.
// The input is split at NUL bytes into arguments (at most 12). Properties checked on every input (a
// violation aborts, which libFuzzer reports with the input):
// - parse_command_line returns or throws io::InputError with a non-empty one-line message; nothing else;
// - whatever it accepts is within the documented limits (options.hpp, command_line.hpp).
// The ordinary suite runs a generated test of the same properties against a grammar oracle
// (tests/test_options.cpp); this target searches further. Build and run: README, "Robustness".
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/command_line.hpp"
#include "io/mechanism_file.hpp"

namespace {

void require(bool condition, const char* what) {
    if (condition) return;
    std::fprintf(stderr, "fuzz property violated: %s\n", what);
    std::abort();
}

template <class T>
void in_range(const std::optional<T>& value, double low, double high, const char* what) {
    if (value) require(*value >= low && *value <= high, what);
}

void check_accepted(const equibal::cli::CommandLine& c) {
    using namespace equibal;
    const int max_states = io::kMaxStates, max_steps = io::kMaxNuSteps;
    in_range(c.run.nu, 0, 1, "run --nu");
    in_range(c.run.states, 3, max_states, "run --states");
    require(c.run.nu_steps >= 2 && c.run.nu_steps <= max_steps, "run --nu-steps");
    in_range(c.solve.nu, 0, 1, "solve --nu");
    in_range(c.solve.states, 3, max_states, "solve --states");
    require(c.sweep.nu_steps >= 2 && c.sweep.nu_steps <= max_steps, "sweep --nu-steps");
    require(c.plot.dpi >= cli::kMinDpi && c.plot.dpi <= cli::kMaxDpi, "plot --dpi");
    require(c.plot.pose_deg >= 0 && c.plot.pose_deg <= 360, "plot --pose");
    require(c.plot.preset != nullptr, "plot --size");
    const cli::AnimateOptions& a = c.animate;
    require(a.frames >= 2 && a.frames <= cli::kMaxFrames, "animate --frames");
    require(a.width >= cli::kMinSide && a.width <= cli::kMaxWidth && a.width % 2 == 0, "animate width");
    require(a.height >= cli::kMinSide && a.height <= cli::kMaxHeight && a.height % 2 == 0, "animate height");
    require(a.fps >= cli::kMinFps && a.fps <= cli::kMaxFps, "animate --fps");
    require(a.gif_width >= cli::kMinGifWidth && a.gif_width <= a.width, "animate --gif-width");
    for (const std::string* text : {&c.run.file, &c.run.out, &c.solve.out, &a.out, &a.file})
        require(text->find('\0') == std::string::npos, "no NUL in a text option");
    for (std::uint64_t limit : {c.run.max_output, c.solve.max_output, c.sweep.max_output, c.plot.max_output, a.max_output})
        require(limit >= 1'000'000, "--max-output");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args = {"equibal"};
    std::string current;
    for (std::size_t i = 0; i < size && args.size() < 13; ++i) {
        if (data[i] == 0) {
            args.push_back(current);
            current.clear();
        } else {
            current += static_cast<char>(data[i]);
        }
    }
    if (args.size() < 13) args.push_back(current);
    for (const std::string& a : args)
        if (a == "--help" || a == "-h" || a == "--version") return 0;  // they print and succeed
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    try {
        check_accepted(equibal::cli::parse_command_line(static_cast<int>(argv.size()), argv.data()));
    } catch (const equibal::io::InputError& e) {
        const std::string message = e.what();
        require(!message.empty() && message.find('\n') == std::string::npos, "a one-line message");
    }
    return 0;
}
