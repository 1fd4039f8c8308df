#include "command_line.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/options.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"

namespace equibal::cli {

namespace {

// --max-output's limits: below 1 MB nothing useful fits; 100 TB is "no limit" for this tool.
constexpr std::uint64_t kMinMaxOutput = 1'000'000, kMaxMaxOutput = 100'000'000'000'000;

// Every value option is taken by CLI11 as text and converted here, after parsing, by the strict parsers:
// CLI11's own conversions accept " 12", "+12", "0x18" and wrap at 32 bits (issue 14). `convert` runs only
// when the option was given.
struct Deferred {
    CLI::Option* option;
    std::string text;
    std::function<void(const std::string& name, const std::string& text)> convert;
};

class Builder {
public:

    // An option whose text is converted by `convert(name, text)` once parsing is done.
    void value(CLI::App* command, const std::string& flags, const std::string& help,
               std::function<void(const std::string&, const std::string&)> convert, const std::string& shown = "") {
        auto d = std::make_unique<Deferred>();
        d->convert = std::move(convert);
        d->option = command->add_option(flags, d->text, help);
        if (!shown.empty()) d->option->default_str(shown);
        deferred_.push_back(std::move(d));
    }

    void convert_given() {
        for (const auto& d : deferred_)
            if (d->option->count() > 0) d->convert(option_name(*d->option), d->text);
    }

private:
    // "--frames" (or "file" for the positional argument), as messages name it.
    static std::string option_name(const CLI::Option& option) {
        const std::vector<std::string>& longs = option.get_lnames();
        if (!longs.empty()) return "--" + longs.front();
        const std::string name = option.get_name();
        return name.empty() ? std::string("file") : name;
    }

    std::vector<std::unique_ptr<Deferred>> deferred_;
};

auto to_int(int& target, long long min, long long max, std::string_view what = "") {
    return [&target, min, max, what = std::string(what)](const std::string& name, const std::string& text) {
        target = static_cast<int>(parse_integer(name, text, min, max, what));
    };
}
auto to_optional_int(std::optional<int>& target, long long min, long long max, std::string_view what = "") {
    return [&target, min, max, what = std::string(what)](const std::string& name, const std::string& text) {
        target = static_cast<int>(parse_integer(name, text, min, max, what));
    };
}
auto to_optional_number(std::optional<double>& target, double min, double max, std::string_view what = "") {
    return [&target, min, max, what = std::string(what)](const std::string& name, const std::string& text) {
        target = parse_number(name, text, min, max, what);
    };
}
auto to_number(double& target, double min, double max, std::string_view what = "") {
    return [&target, min, max, what = std::string(what)](const std::string& name, const std::string& text) {
        target = parse_number(name, text, min, max, what);
    };
}
auto to_text(std::string& target) {
    return [&target](const std::string& name, const std::string& text) { target = non_empty(name, text); };
}
auto to_size(std::uint64_t& target) {
    return [&target](const std::string& name, const std::string& text) {
        target = parse_size(name, text, kMinMaxOutput, kMaxMaxOutput);
    };
}

constexpr const char* kNuWhat = "(0: shaking force only, 1: shaking moment only)";
constexpr const char* kStatesWhat = "(crank angles over one turn)";
constexpr const char* kFileHelp = "mechanism file (TOML), - for standard input; default: the paper's case";
constexpr const char* kOutHelp = "output folder; default: output/<name>/";
constexpr const char* kMaxOutputHelp =
    "refuse a request estimated to write more than SIZE (e.g. 500MB, 10GB; default 2GB)";

// The first argument that is not an option names the subcommand: CLI11 says only "A subcommand is required"
// for `equibal bogus` (the main command has no value options, so no option's value can come first).
void refuse_unknown_subcommand(const CLI::App& app, int argc, const char* const* argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string_view argument = argv[i];
        if (argument.starts_with("-")) {
            if (argument == "--") return;
            continue;
        }
        std::string names;
        for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
            if (command->get_name() == argument) return;
            names += (names.empty() ? "" : ", ") + command->get_name();
        }
        throw io::InputError(fmt::format("unknown subcommand \"{}\" (the subcommands are {}; see equibal --help)",
                                         io::escaped(argument), names));
    }
}

// CLI11's "NAME was given a disallowed flag override" (`--frames=3`) as this program words it.
std::optional<std::string> flag_given_a_value(const std::string& what) {
    constexpr std::string_view kSuffix = " was given a disallowed flag override";
    if (!what.ends_with(kSuffix)) return std::nullopt;
    const std::string name = what.substr(0, what.size() - kSuffix.size());
    const std::string flag = (name.size() == 1 ? "-" : "--") + name;
    // `run --frames` and `animate --frames N` share a name: say which sets the number of frames.
    const std::string hint = name == "frames"
                                 ? "run --frames writes the animation's frames into frames/; their number is "
                                   "equibal animate --frames N"
                                 : "give " + flag + " alone";
    return fmt::format("{} is a flag and takes no value ({}; see equibal --help)", flag, hint);
}

}  // namespace

CommandLine parse_command_line(int argc, const char* const* argv) {
    CommandLine cl;
    CLI::App app{"equibal: dimensionally consistent dynamic balancing of planar linkages (slider-cranks, four-bars, any linkage drawn as points, links and slides)"};
    app.set_version_flag("--version", std::string("equibal ") + EQUIBAL_VERSION);
    app.require_subcommand(1);
    // A flag takes no value: CLI11 would read `run --frames=3` as --frames and write 72 frames (issue 21).
    // Set before the subcommands are added, which copy it.
    app.option_defaults()->disable_flag_override();
    Builder b;

    RunOptions& run = cl.run;
    CLI::App* run_app = app.add_subcommand(
        "run", "the main job: solve, sweep nu, plot, animate, and write report.html and report.pdf beside it all");
    b.value(run_app, "file", kFileHelp, to_text(run.file));
    b.value(run_app, "-o,--out", kOutHelp, to_text(run.out));
    b.value(run_app, "--nu", "weight of the shaking moment in Eq. 8, in [0, 1]", to_optional_number(run.nu, 0, 1, kNuWhat));
    b.value(run_app, "--states", "crank angles over one turn, >= 3",
            to_optional_int(run.states, 3, io::kMaxStates, kStatesWhat));
    b.value(run_app, "--nu-steps", "number of values of nu in the sweep, >= 2", to_int(run.nu_steps, 2, io::kMaxNuSteps),
            "11");
    b.value(run_app, "--max-output", kMaxOutputHelp, to_size(run.max_output), "2GB");
    run_app->add_flag("-q,--quiet", run.quiet, "no progress; print only the reports' paths");
    bool run_no_animation = false;
    run_app->add_flag("--no-animation", run_no_animation, "no animation (where OpenGL cannot start)");
    run_app->add_flag("--frames", run.frames, "also write every frame of the animation to frames/ (as equibal animate does)");

    SolveOptions& solve = cl.solve;
    CLI::App* solve_app = app.add_subcommand("solve", "balance one mechanism and write results.json and curves.csv");
    b.value(solve_app, "file", kFileHelp, to_text(solve.file));
    b.value(solve_app, "-o,--out", kOutHelp, to_text(solve.out));
    b.value(solve_app, "--nu", "weight of the shaking moment in Eq. 8, in [0, 1]",
            to_optional_number(solve.nu, 0, 1, kNuWhat));
    b.value(solve_app, "--states", "crank angles over one turn, >= 3",
            to_optional_int(solve.states, 3, io::kMaxStates, kStatesWhat));
    b.value(solve_app, "--max-output", kMaxOutputHelp, to_size(solve.max_output), "2GB");

    SweepOptions& sweep = cl.sweep;
    CLI::App* sweep_app = app.add_subcommand("sweep", "optimum for nu = 0 ... 1: write pareto.csv and pareto.{pdf,svg,png}");
    b.value(sweep_app, "file", kFileHelp, to_text(sweep.file));
    b.value(sweep_app, "-o,--out", kOutHelp, to_text(sweep.out));
    b.value(sweep_app, "--nu-steps", "number of values of nu, >= 2", to_int(sweep.nu_steps, 2, io::kMaxNuSteps), "11");
    b.value(sweep_app, "--states", "crank angles over one turn, >= 3",
            to_optional_int(sweep.states, 3, io::kMaxStates, kStatesWhat));
    b.value(sweep_app, "--max-output", kMaxOutputHelp, to_size(sweep.max_output), "2GB");

    PlotOptions& plot = cl.plot;
    CLI::App* plot_app = app.add_subcommand(
        "plot", "balance one mechanism and write its figures (Fig. 3 and more), fig3.tex and curves.csv");
    b.value(plot_app, "file", kFileHelp, to_text(plot.file));
    b.value(plot_app, "-o,--out", kOutHelp, to_text(plot.out));
    b.value(
        plot_app, "--size", "size preset: springer, ieee, elsevier or slide",
        [&plot](const std::string& name, const std::string& text) {
            plot.preset = render::find_preset(text);
            if (plot.preset == nullptr) {
                std::string names;
                for (const render::SizePreset& p : render::kSizePresets)
                    names += std::string(names.empty() ? "" : ", ") + std::string(p.name);
                throw io::InputError(fmt::format("{}: unknown preset \"{}\" (one of {})", name, io::escaped(text), names));
            }
        },
        std::string(render::kDefaultPreset.name));
    b.value(
        plot_app, "--format", "comma-separated file formats: pdf, svg, png",
        [&plot](const std::string& name, const std::string& text) {
            if (std::string problem; !render::parse_formats(text, plot.formats, problem))
                throw io::InputError(fmt::format("{}: {} (a comma-separated list of pdf, svg, png)", name, problem));
        },
        "pdf,svg,png");
    b.value(plot_app, "--dpi", "PNG resolution [dots per inch]", to_int(plot.dpi, kMinDpi, kMaxDpi, "(dots per inch)"),
            std::to_string(render::kDefaultDpi));
    b.value(plot_app, "--pose", "crank angle at which mechanism.* and centre_of_mass.* draw the linkage [deg]",
            to_number(plot.pose_deg, 0, 360, "(degrees)"), "60");
    b.value(plot_app, "--max-output", kMaxOutputHelp, to_size(plot.max_output), "2GB");

    AnimateOptions& animate = cl.animate;
    CLI::App* animate_app = app.add_subcommand(
        "animate", "balance one mechanism and animate both designs over a turn: frames/*.png, animation.mp4, animation.gif");
    b.value(animate_app, "file", kFileHelp, to_text(animate.file));
    b.value(animate_app, "-o,--out", kOutHelp, to_text(animate.out));
    b.value(animate_app, "--nu", "weight of the shaking moment in Eq. 8, in [0, 1]",
            to_optional_number(animate.nu, 0, 1, kNuWhat));
    b.value(animate_app, "--states", "crank angles over one turn, >= 3",
            to_optional_int(animate.states, 3, io::kMaxStates, kStatesWhat));
    b.value(animate_app, "--frames", "frames over one turn", to_int(animate.frames, 2, kMaxFrames), "72");
    b.value(
        animate_app, "--resolution", "frame size WIDTHxHEIGHT [px]",
        [&animate](const std::string& name, const std::string& text) {
            const Resolution r = parse_resolution(name, text, kMinSide, kMaxWidth, kMaxHeight, true);
            animate.width = r.width;
            animate.height = r.height;
        },
        "1280x720");
    b.value(animate_app, "--fps", "frames per second of the MP4 and the GIF", to_number(animate.fps, kMinFps, kMaxFps),
            "24");
    std::string gif_width_text;
    CLI::Option* gif_width_option =
        animate_app->add_option("--gif-width", gif_width_text, "width of the GIF [px]")->default_str("640");
    b.value(
        animate_app, "--gl", "OpenGL backend: auto (EGL, then OSMesa), egl or osmesa",
        [&animate](const std::string& name, const std::string& text) {
            try {
                animate.backend = render::gl::parse_backend(non_empty(name, text));
                animate.gl = text;
            } catch (const std::invalid_argument& e) {
                throw io::InputError(fmt::format("{}: {}", name, e.what()));
            }
        },
        "auto");
    b.value(animate_app, "--max-output", kMaxOutputHelp, to_size(animate.max_output), "2GB");
    animate_app->add_flag("-q,--quiet", animate.quiet, "no progress on stderr");

    refuse_unknown_subcommand(app, argc, argv);
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --version
        cl.exit_code = app.exit(e);
        return cl;
    } catch (const CLI::ArgumentMismatch& e) {
        throw io::InputError(flag_given_a_value(e.what()).value_or(io::one_line(e.what()) + " (see equibal --help)"));
    } catch (const CLI::ParseError& e) {
        throw io::InputError(fmt::format("{} (see equibal --help)", io::one_line(e.what())));
    }
    b.convert_given();
    // The GIF's width is bounded by the frames' width, known once --resolution is, and must leave the GIF a
    // few pixels high. The default, 640, widens for flat frames (7680x64 gave a GIF 5 px high, issue 14).
    const auto gif_height = [&](long long gif_width) {
        return std::max<long long>(1, std::llround(static_cast<double>(animate.height) * gif_width / animate.width));
    };
    if (gif_width_option->count() > 0) {
        animate.gif_width = static_cast<int>(
            parse_integer("--gif-width", gif_width_text, kMinGifWidth, animate.width, "(at most the frames' width)"));
        const long long least = std::min<long long>(kMinGifHeight, animate.height);
        if (gif_height(animate.gif_width) < least)
            throw io::InputError(fmt::format(
                "--gif-width: {} makes the GIF {} px high from {}x{} frames; at least {} px high needs --gif-width {} "
                "or more",
                animate.gif_width, gif_height(animate.gif_width), animate.width, animate.height, least,
                (least * animate.width + animate.height - 1) / animate.height));
    } else {
        const long long least = std::min<long long>(64, animate.height);
        const long long wide = (least * animate.width + animate.height - 1) / animate.height;
        animate.gif_width = static_cast<int>(std::min<long long>(animate.width, std::max<long long>(640, wide)));
    }

    if (run_app->parsed()) {
        cl.command = CommandLine::Command::run;
        run.animation = !run_no_animation;
    } else if (solve_app->parsed()) {
        cl.command = CommandLine::Command::solve;
    } else if (sweep_app->parsed()) {
        cl.command = CommandLine::Command::sweep;
    } else if (plot_app->parsed()) {
        cl.command = CommandLine::Command::plot;
    } else {
        cl.command = CommandLine::Command::animate;
    }
    return cl;
}

}  // namespace equibal::cli
