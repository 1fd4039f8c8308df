// equibal: the command line. Reads a mechanism (or takes the paper's case), balances it, prints the
// paper's Table 2 and writes the results. The only place that catches and prints errors:
//   exit 0 success (and --help, --version), 2 bad input or unwritable output (nothing written),
//   1 anything else (a bug or a mechanism the solver cannot handle).
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/run.hpp"
#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"
#include "io/results.hpp"
#include "render/animation.hpp"
#include "render/figures.hpp"
#include "render/numbers.hpp"
#include "render/text.hpp"

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace equibal;

constexpr int kExitInputError = 2;
constexpr int kExitFailure = 1;

struct SolveOptions {
    std::string file;  // empty: the paper's case
    std::string out;   // empty: output/<name>/
    std::optional<double> nu;
    std::optional<int> states;
};

struct SweepOptions {
    std::string file;
    std::string out;
    std::optional<int> states;
    int nu_steps = 11;
};

struct PlotOptions {
    std::string file;
    std::string out;
    std::string size = std::string(render::kDefaultPreset.name);
    std::string formats = "pdf,svg,png";
    int dpi = render::kDefaultDpi;
    double pose_deg = 60.0;
};

struct AnimateOptions {
    std::string file;
    std::string out;
    std::optional<double> nu;
    std::optional<int> states;
    int frames = 72;
    std::string resolution = "1280x720";
    double fps = 24.0;
    int gif_width = 640;
    std::string gl = "auto";
    bool quiet = false;
};

// ---------------------------------------------------------------------------------------------------------
// Input and output locations

// An empty `file` is the paper's case: the command line refuses an empty argument, so "" is never given.
Problem load_problem(const std::string& file) { return file.empty() ? io::paper_problem() : io::read_problem(file); }

std::string source_label(const std::string& file) {
    if (file.empty()) return "the paper's case (embedded)";
    return file == "-" ? "standard input" : io::escaped_path(file);
}

fs::path output_folder(const std::string& out, const Problem& problem) {
    return out.empty() ? io::default_output_folder(problem) : fs::path(out);
}

void print_written(const fs::path& folder, const std::vector<io::OutputFile>& files) {
    std::string names;
    for (const io::OutputFile& f : files) names += fmt::format("{}{}", names.empty() ? "" : ", ", f.name);
    fmt::print("\nwrote {} to {}\n", names, io::escaped_path(folder.string()));
}

// ---------------------------------------------------------------------------------------------------------
// solve

// The paper's Table 2: bounds, initial guess and optimum of every design variable, from the description.
void print_design_table(const Solution& s) {
    fmt::print("{:<9}{:>19}{:>19}{:>19}{:>19}  {}\n", "Variable", "lower", "upper", "z0", "optimum", "units");
    for (std::size_t i = 0; i < s.design.size(); ++i) {
        const DesignVariable& v = s.design[i];
        fmt::print("{:<9}{:>19.15f}{:>19.15f}{:>19.15f}{:>19.15f}  [{}]{}\n", v.name, v.lower, v.upper, s.initial.z[i],
                   s.balanced.z[i], v.unit, v.no_effect ? "  (no effect: kept at z0)" : "");
    }
}

// A change as every output prints it (render/numbers.hpp), in ASCII: "-65.93 %", "+61.15 %", "unchanged".
std::string change_text(const Change& c) {
    if (c.trend == Trend::Unchanged) return "unchanged";
    if (std::isnan(c.percent)) return "from zero";
    return render::ascii(render::signed_percent(c.percent));
}

// The peaks of the summary; a value that is rounding as "~0".
void print_peaks(const Solution& s) {
    fmt::print("\n{:<22}{:>14}{:>14}{:>12}\n", "peak shaking", "initial", "balanced", "change");
    auto value = [](const SeriesSummary& q, double v) {
        return q.rounding(v) ? std::string("~0") : render::ascii(render::significant_text(v));
    };
    for (const auto& [label, q] : {std::pair{"  torque [N m]", &s.summary.torque},
                                   std::pair{"  force x [N]", &s.summary.force_x},
                                   std::pair{"  force y [N]", &s.summary.force_y}})
        fmt::print("{:<22}{:>14}{:>14}{:>12}\n", label, value(*q, q->initial.peak), value(*q, q->balanced.peak),
                   change_text(q->peak_change));
}

void print_optimizer(const OptimizerReport& o) {
    fmt::print("\noptimizer: {}, {}, {} starts, {} evaluations, {:.3f} s, projected gradient norm {:.3g}\n",
               o.algorithm, o.status, o.starts, o.evaluations, o.seconds, o.projected_gradient_norm);
    fmt::print("global optimum: {}\n", o.global);
    if (o.flat_directions > 0)
        fmt::print("not unique: f is flat along {} direction(s) of the variables inside their bounds; this optimum "
                   "is one of a family of equally good designs\n",
                   o.flat_directions);
}

void print_solve_report(const Solution& s) {
    fmt::print("\n");
    print_design_table(s);
    fmt::print("\nobjective (Eq. 8): {:.6g} -> {:.6g}\n", s.initial.objective, s.balanced.objective);
    print_peaks(s);
    print_optimizer(s.optimizer);
}

int run_solve(const SolveOptions& options) {
    Problem problem = load_problem(options.file);
    io::apply_overrides(problem, options.nu, options.states);
    const fs::path folder = output_folder(options.out, problem);
    io::check_output_folder(folder);
    fmt::print("equibal {}: balancing {} from {} (nu = {}, {} states)\n", EQUIBAL_VERSION,
               io::escaped(problem.mechanism.name), source_label(options.file), problem.settings.nu,
               problem.settings.states);
    std::fflush(stdout);

    const PreparedProblem prepared = prepare(problem);
    const BalancingResult result = balance(prepared, problem.settings.nu);
    const Solution solution = describe(prepared, result);
    print_solve_report(solution);

    const std::vector<io::OutputFile> files = {{"results.json", io::results_json(solution)},
                                               {"curves.csv", io::curves_csv(solution)}};
    io::write_files(folder, files);
    print_written(folder, files);
    return 0;
}

// ---------------------------------------------------------------------------------------------------------
// plot

constexpr int kMinDpi = 36, kMaxDpi = 2400;  // beyond 2400 dpi a 174 mm figure is a 16000-pixel PNG

std::string creator() { return std::string("equibal ") + EQUIBAL_VERSION; }

std::vector<io::OutputFile> output_files(std::vector<render::RenderedFile> rendered) {
    std::vector<io::OutputFile> files;
    files.reserve(rendered.size());
    for (render::RenderedFile& r : rendered) files.push_back({std::move(r.name), std::move(r.content)});
    return files;
}

int run_plot(const PlotOptions& options) {
    // Every option is checked before anything is computed: bad input writes nothing.
    const render::SizePreset* preset = render::find_preset(options.size);
    if (preset == nullptr) {
        std::string names;
        for (const render::SizePreset& p : render::kSizePresets) names += std::string(names.empty() ? "" : ", ") + std::string(p.name);
        throw io::InputError(fmt::format("--size: unknown preset \"{}\" (one of {})", options.size, names));
    }
    render::Formats formats;
    if (std::string problem; !render::parse_formats(options.formats, formats, problem))
        throw io::InputError(fmt::format("--format: {} (a comma-separated list of pdf, svg, png)", problem));
    if (options.dpi < kMinDpi || options.dpi > kMaxDpi)
        throw io::InputError(fmt::format("--dpi: {} is outside [{}, {}]", options.dpi, kMinDpi, kMaxDpi));
    if (!(options.pose_deg >= 0.0 && options.pose_deg <= 360.0))
        throw io::InputError(fmt::format("--pose: {} is outside [0, 360] degrees", options.pose_deg));
    render::require_fonts();

    const Problem problem = load_problem(options.file);
    const fs::path folder = output_folder(options.out, problem);
    io::check_output_folder(folder);
    fmt::print("equibal {}: figures of {} from {} ({} preset, {} dpi)\n", EQUIBAL_VERSION, problem.mechanism.name,
               source_label(options.file), preset->name, options.dpi);
    std::fflush(stdout);

    const PreparedProblem prepared = prepare(problem);
    const Solution solution = describe(prepared, balance(prepared, problem.settings.nu));
    const render::FigureOptions figure_options{*preset, options.pose_deg};
    std::vector<io::OutputFile> files =
        output_files(render::render_all(render::solution_figures(solution, figure_options), formats, options.dpi, creator()));
    // fig3.tex typesets Fig. 3 from curves.csv: both go beside the figures.
    files.push_back({"fig3.tex", render::fig3_tex(solution, *preset)});
    files.push_back({"curves.csv", io::curves_csv(solution)});
    io::write_files(folder, files);
    print_written(folder, files);
    return 0;
}

// ---------------------------------------------------------------------------------------------------------
// animate

constexpr int kMaxFrames = 3600;
constexpr int kMinSide = 64, kMaxWidth = 7680, kMaxHeight = 4320;

// "1280x720" -> {1280, 720}: both even (H.264 in 4:2:0) and within [64, 7680] x [64, 4320].
std::pair<int, int> parse_resolution(const std::string& text) {
    int width = 0, height = 0;
    char separator = 0, rest = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &separator, &height, &rest) != 3 || separator != 'x')
        throw io::InputError(fmt::format("--resolution: \"{}\" is not WIDTHxHEIGHT (e.g. 1280x720)", text));
    if (width < kMinSide || width > kMaxWidth || height < kMinSide || height > kMaxHeight)
        throw io::InputError(fmt::format("--resolution: {}x{} is outside [{}, {}] x [{}, {}]", width, height, kMinSide,
                                         kMaxWidth, kMinSide, kMaxHeight));
    if (width % 2 != 0 || height % 2 != 0)
        throw io::InputError(fmt::format("--resolution: {}x{} has an odd side (H.264 in 4:2:0 needs even sides)", width, height));
    return {width, height};
}

// Progress on stderr: a bar redrawn in place on a terminal, a line at each quarter otherwise.
class ProgressReport {
public:
    explicit ProgressReport(bool quiet) : quiet_(quiet), terminal_(isatty(STDERR_FILENO) == 1) {}
    void operator()(const render::Progress& p) {
        if (quiet_) return;
        if (terminal_) {
            constexpr int kWidth = 30;
            const int filled = p.total > 0 ? kWidth * p.encoded / p.total : kWidth;
            fmt::print(stderr, "\r[{:=<{}}{:<{}}] {}/{} frames rendered, {} encoded{}\x1b[K", "", filled, "", kWidth - filled,
                       p.rendered, p.total, p.encoded, p.finishing ? ", writing the MP4 and GIF" : "");
            if (p.finishing && p.encoded == p.total) finished_line_ = true;
            std::fflush(stderr);
            return;
        }
        const int quarter = p.total > 0 ? 4 * p.encoded / p.total : 4;
        if (quarter > last_quarter_) {
            last_quarter_ = quarter;
            fmt::print(stderr, "{}/{} frames rendered, {} encoded\n", p.rendered, p.total, p.encoded);
        }
        if (p.finishing && !finishing_said_) {
            finishing_said_ = true;
            fmt::print(stderr, "writing the MP4 and GIF\n");
        }
    }
    ~ProgressReport() {
        if (!quiet_ && terminal_ && finished_line_) fmt::print(stderr, "\n");
    }

private:
    bool quiet_, terminal_;
    int last_quarter_ = 0;
    bool finishing_said_ = false, finished_line_ = false;
};

int run_animate(const AnimateOptions& options) {
    // Every option is checked before anything is computed: bad input writes nothing.
    if (options.frames < 2 || options.frames > kMaxFrames)
        throw io::InputError(fmt::format("--frames: {} is outside [2, {}]", options.frames, kMaxFrames));
    const auto [width, height] = parse_resolution(options.resolution);
    if (!(options.fps >= 1.0 && options.fps <= 120.0))
        throw io::InputError(fmt::format("--fps: {} is outside [1, 120]", options.fps));
    if (options.gif_width < 16 || options.gif_width > width)
        throw io::InputError(fmt::format("--gif-width: {} is outside [16, {}] (the frames' width)", options.gif_width, width));
    render::gl::Backend backend = render::gl::Backend::automatic;
    try {
        backend = render::gl::parse_backend(options.gl);
    } catch (const std::invalid_argument& e) {
        throw io::InputError(fmt::format("--gl: {}", e.what()));
    }
    render::require_fonts();

    Problem problem = load_problem(options.file);
    io::apply_overrides(problem, options.nu, options.states);
    const fs::path folder = output_folder(options.out, problem);
    io::check_output_folder(folder);
    fmt::print("equibal {}: animating {} from {} ({} frames of {}x{} at {} fps, GIF {} px wide)\n", EQUIBAL_VERSION,
               problem.mechanism.name, source_label(options.file), options.frames, width, height, options.fps,
               options.gif_width);
    std::fflush(stdout);

    const PreparedProblem prepared = prepare(problem);
    const Solution solution = describe(prepared, balance(prepared, problem.settings.nu));

    render::FrameSettings frame_settings;
    frame_settings.frames = options.frames;
    frame_settings.width = width;
    frame_settings.height = height;
    frame_settings.backend = backend;
    std::unique_ptr<render::FrameRenderer> renderer;
    try {
        renderer = std::make_unique<render::FrameRenderer>(solution, frame_settings);
    } catch (const render::gl::ContextError& e) {
        throw std::runtime_error(fmt::format("--gl {}: {}", options.gl, e.what()));
    }
    for (const std::string& failure : renderer->backend_failures()) fmt::print("could not start {}\n", failure);
    fmt::print("rendering with {}\n", renderer->context().description());
    std::fflush(stdout);

    render::EncoderSettings encoder_settings;
    encoder_settings.fps = options.fps;
    encoder_settings.gif_width = options.gif_width;
    const auto start = std::chrono::steady_clock::now();
    render::AnimationFiles animation;
    {
        ProgressReport report(options.quiet);
        animation = render::render_animation(*renderer, encoder_settings, std::ref(report));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    renderer.reset();

    // The frames under frames/ and the videos beside them: one transaction, all of them or none.
    const std::size_t frame_count = animation.frames.size();
    std::vector<io::OutputFile> files;
    for (std::size_t k = 0; k < frame_count; ++k)
        files.push_back({render::frame_file_name(static_cast<int>(k)), std::move(animation.frames[k])});
    files.push_back({render::kMp4FileName, std::move(animation.mp4)});
    files.push_back({render::kGifFileName, std::move(animation.gif)});
    io::write_files(folder, files);
    // Frames of an earlier, longer run would pass for this one's: remove them.
    std::error_code ignored;
    for (int k = static_cast<int>(frame_count);; ++k) {
        const fs::path stale = folder / render::frame_file_name(k);
        if (!fs::exists(stale, ignored)) break;
        fs::remove(stale, ignored);
    }
    fmt::print("\nrendered and encoded {} frames in {:.2f} s\n", frame_count, seconds);
    fmt::print("wrote {} ... {}, {}, {} to {}\n", render::frame_file_name(0),
               render::frame_file_name(static_cast<int>(frame_count) - 1), render::kMp4FileName, render::kGifFileName,
               folder.string());
    return 0;
}

// ---------------------------------------------------------------------------------------------------------
// sweep

void print_front(const std::vector<ParetoPoint>& front) {
    fmt::print("\n{:>6}{:>14}{:>14}{:>14}   {}\n{:>48}{:>12}{:>12}{:>12}\n", "nu", "objective", "rms Pi4", "rms Pi5",
               "change of the peak shaking", "", "torque", "force x", "force y");
    for (const ParetoPoint& p : front)
        fmt::print("{:>6.3f}{:>14.6g}{:>14.6g}{:>14.6g}{:>12}{:>12}{:>12}\n", p.nu, p.objective, p.rms_force_coefficient,
                   p.rms_torque_coefficient, change_text(p.torque_change), change_text(p.force_x_change),
                   change_text(p.force_y_change));
}

int run_sweep(const SweepOptions& options) {
    Problem problem = load_problem(options.file);
    io::apply_overrides(problem, std::nullopt, options.states);
    io::check_nu_steps(options.nu_steps);
    const fs::path folder = output_folder(options.out, problem);
    io::check_output_folder(folder);
    fmt::print("equibal {}: force-moment trade-off of {} from {} ({} values of nu, {} states)\n", EQUIBAL_VERSION,
               io::escaped(problem.mechanism.name), source_label(options.file), options.nu_steps,
               problem.settings.states);
    std::fflush(stdout);

    render::require_fonts();  // before the sweep: pareto.* needs the fonts
    const PreparedProblem prepared = prepare(problem);
    const std::vector<ParetoPoint> front = pareto_front(prepared, options.nu_steps);
    print_front(front);
    // The figure marks the file's own optimum: the sweep's where its nu is one of them, else solved here.
    const auto in_sweep = std::find_if(front.begin(), front.end(), [&](const ParetoPoint& p) {
        return std::abs(p.nu - problem.settings.nu) < 1e-12;
    });
    const ParetoPoint file_optimum = in_sweep != front.end() ? *in_sweep : pareto_front(prepared, 1).front();

    std::vector<io::OutputFile> files = output_files(
        render::render_all({render::pareto_figure(front, file_optimum)}, {}, render::kDefaultDpi, creator()));
    files.insert(files.begin(),
                 {"pareto.csv", io::pareto_csv(front, std::vector<std::string>(kDesignNames.begin(), kDesignNames.end()))});
    io::write_files(folder, files);
    print_written(folder, files);
    return 0;
}

// ---------------------------------------------------------------------------------------------------------
// The command line

// Error messages are one line, whatever they quote.
std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

void print_error(const std::string& message) { fmt::print(stderr, "equibal: error: {}\n", one_line(message)); }

// Lets an option left out stay "not given" (std::nullopt) rather than take a default.
template <class T>
void set_if_given(const CLI::Option* option, const T& value, std::optional<T>& target) {
    if (option->count() > 0) target = value;
}

// An empty argument is a mistake (an unset shell variable), never "the default": `solve ""` is not the
// paper's case and `--nu ""` is not nu = 0.
const CLI::Validator kNotEmpty(
    [](const std::string& value) {
        return value.empty() ? std::string("must not be an empty argument") : std::string();
    },
    "", "NOT_EMPTY");

int run(int argc, char** argv) {
    CLI::App app{"equibal: dimensionally consistent dynamic balancing of slider-crank mechanisms"};
    app.set_version_flag("--version", std::string("equibal ") + EQUIBAL_VERSION);
    app.require_subcommand(1);

    cli::RunOptions run_options;
    double run_nu = 0.0;
    int run_states = 0;
    CLI::App* run_app = app.add_subcommand(
        "run", "the main job: solve, sweep nu, plot, animate, and write report.html and report.pdf beside it all");
    run_app
        ->add_option("file", run_options.file, "mechanism file (TOML), - for standard input; default: the paper's case")
        ->check(kNotEmpty);
    run_app->add_option("-o,--out", run_options.out, "output folder; default: output/<name>/")->check(kNotEmpty);
    const CLI::Option* run_nu_option =
        run_app->add_option("--nu", run_nu, "weight of the shaking moment in Eq. 8, in [0, 1]")->check(kNotEmpty);
    const CLI::Option* run_states_option =
        run_app->add_option("--states", run_states, "crank angles over one turn, >= 3")->check(kNotEmpty);
    run_app->add_option("--nu-steps", run_options.nu_steps, "number of values of nu in the sweep, >= 2")
        ->capture_default_str()
        ->check(kNotEmpty);
    run_app->add_flag("-q,--quiet", run_options.quiet, "no progress; print only the reports' paths");
    bool run_no_animation = false;
    run_app->add_flag("--no-animation", run_no_animation, "no animation (where OpenGL cannot start)");
    run_app->add_flag("--frames", run_options.frames,
                      "also write every frame of the animation to frames/ (as equibal animate does)");

    SolveOptions solve;
    double nu = 0.0;
    int states = 0;
    CLI::App* solve_app = app.add_subcommand("solve", "balance one mechanism and write results.json and curves.csv");
    solve_app->add_option("file", solve.file, "mechanism file (TOML), - for standard input; default: the paper's case")
        ->check(kNotEmpty);
    solve_app->add_option("-o,--out", solve.out, "output folder; default: output/<name>/")->check(kNotEmpty);
    const CLI::Option* nu_option =
        solve_app->add_option("--nu", nu, "weight of the shaking moment in Eq. 8, in [0, 1]")->check(kNotEmpty);
    const CLI::Option* states_option =
        solve_app->add_option("--states", states, "crank angles over one turn, >= 3")->check(kNotEmpty);

    SweepOptions sweep;
    int sweep_states = 0;
    CLI::App* sweep_app = app.add_subcommand("sweep", "optimum for nu = 0 ... 1: write pareto.csv and pareto.{pdf,svg,png}");
    sweep_app->add_option("file", sweep.file, "mechanism file (TOML), - for standard input; default: the paper's case")
        ->check(kNotEmpty);
    sweep_app->add_option("-o,--out", sweep.out, "output folder; default: output/<name>/")->check(kNotEmpty);
    sweep_app->add_option("--nu-steps", sweep.nu_steps, "number of values of nu, >= 2")
        ->capture_default_str()
        ->check(kNotEmpty);
    const CLI::Option* sweep_states_option =
        sweep_app->add_option("--states", sweep_states, "crank angles over one turn, >= 3")->check(kNotEmpty);

    PlotOptions plot;
    CLI::App* plot_app = app.add_subcommand("plot", "balance one mechanism and write its figures (Fig. 3 and more), fig3.tex and curves.csv");
    plot_app->add_option("file", plot.file, "mechanism file (TOML), - for standard input; default: the paper's case")
        ->check(kNotEmpty);
    plot_app->add_option("-o,--out", plot.out, "output folder; default: output/<name>/")->check(kNotEmpty);
    plot_app->add_option("--size", plot.size, "size preset: springer, ieee, elsevier or slide")->capture_default_str();
    plot_app->add_option("--format", plot.formats, "comma-separated file formats: pdf, svg, png")->capture_default_str();
    plot_app->add_option("--dpi", plot.dpi, "PNG resolution [dots per inch]")->capture_default_str();
    plot_app->add_option("--pose", plot.pose_deg, "crank angle at which mechanism.* and centre_of_mass.* draw the linkage [deg]")
        ->capture_default_str();

    AnimateOptions animate;
    double animate_nu = 0.0;
    int animate_states = 0;
    CLI::App* animate_app = app.add_subcommand(
        "animate", "balance one mechanism and animate both designs over a turn: frames/*.png, animation.mp4, animation.gif");
    animate_app->add_option("file", animate.file, "mechanism file (TOML); default: the paper's case");
    animate_app->add_option("-o,--out", animate.out, "output folder; default: output/<name>/");
    const CLI::Option* animate_nu_option =
        animate_app->add_option("--nu", animate_nu, "weight of the shaking moment in Eq. 8, in [0, 1]");
    const CLI::Option* animate_states_option =
        animate_app->add_option("--states", animate_states, "crank angles over one turn, >= 3");
    animate_app->add_option("--frames", animate.frames, "frames over one turn")->capture_default_str();
    animate_app->add_option("--resolution", animate.resolution, "frame size WIDTHxHEIGHT [px]")->capture_default_str();
    animate_app->add_option("--fps", animate.fps, "frames per second of the MP4 and the GIF")->capture_default_str();
    animate_app->add_option("--gif-width", animate.gif_width, "width of the GIF [px]")->capture_default_str();
    animate_app->add_option("--gl", animate.gl, "OpenGL backend: auto (EGL, then OSMesa), egl or osmesa")->capture_default_str();
    animate_app->add_flag("-q,--quiet", animate.quiet, "no progress on stderr");

    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        print_error(fmt::format("{} (see equibal --help)", e.what()));
        return kExitInputError;
    }

    if (run_app->parsed()) {
        set_if_given(run_nu_option, run_nu, run_options.nu);
        set_if_given(run_states_option, run_states, run_options.states);
        run_options.animation = !run_no_animation;
        return cli::run_command(run_options);
    }
    if (solve_app->parsed()) {
        set_if_given(nu_option, nu, solve.nu);
        set_if_given(states_option, states, solve.states);
        return run_solve(solve);
    }
    if (plot_app->parsed()) return run_plot(plot);
    if (animate_app->parsed()) {
        set_if_given(animate_nu_option, animate_nu, animate.nu);
        set_if_given(animate_states_option, animate_states, animate.states);
        return run_animate(animate);
    }
    set_if_given(sweep_states_option, sweep_states, sweep.states);
    return run_sweep(sweep);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const io::InputError& e) {
        print_error(e.what());
        return kExitInputError;
    } catch (const io::OutputError& e) {
        print_error(e.what());
        return kExitInputError;
    } catch (const std::exception& e) {
        print_error(e.what());
        return kExitFailure;
    } catch (...) {
        print_error("unknown failure");
        return kExitFailure;
    }
}
