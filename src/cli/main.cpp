// equibal: the command line. Reads a mechanism (or takes the paper's case), balances it, prints the
// paper's Table 2 and writes the results. The only place that catches and prints errors:
//   exit 0 success (and --help, --version), 2 bad input or unwritable output (nothing written),
//   1 anything else (a bug or a mechanism the solver cannot handle).
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/command_line.hpp"
#include "cli/commands.hpp"
#include "cli/estimate.hpp"
#include "cli/run.hpp"
#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"
#include "io/output_transaction.hpp"
#include "io/results.hpp"
#include "render/animation/animation.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/numbers.hpp"
#include "render/plot/text.hpp"

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace equibal;

constexpr int kExitInputError = 2;
constexpr int kExitFailure = 1;

using cli::AnimateOptions;
using cli::PlotOptions;
using cli::SolveOptions;
using cli::SweepOptions;
using cli::source_label;

// ---------------------------------------------------------------------------------------------------------
// Input and output locations

// An empty `file` is the paper's case: the command line refuses an empty argument, so "" is never given.
Problem load_problem(const std::string& file) { return file.empty() ? io::paper_problem() : io::read_problem(file); }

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

// The paper's Table 2: bounds, initial guess and optimum of every design variable, from the description,
// to the report's digits.
void print_design_table(const Solution& s) {
    fmt::print("{:<9}{:>17}{:>17}{:>17}{:>17}  {}\n", "Variable", "lower", "upper", "z0", "optimum", "units");
    for (std::size_t i = 0; i < s.design.size(); ++i) {
        const DesignVariable& v = s.design[i];
        // As the report's Table 2: a value within rounding of zero (1e-9 of the variable's range) as "~0".
        auto value = [&v](double x) {
            if (x != 0.0 && std::abs(x) <= kRoundingFraction * (v.upper - v.lower)) return std::string("~0");
            return render::ascii(render::significant_text(x, render::kDesignDigits));
        };
        fmt::print("{:<9}{:>17}{:>17}{:>17}{:>17}  [{}]{}\n", v.name, value(v.lower), value(v.upper), value(s.initial.z[i]),
                   value(s.balanced.z[i]), v.unit, v.no_effect ? "  (no effect: kept at z0)" : "");
    }
}

// A change as every output prints it (render/plot/numbers.hpp), in ASCII: "-65.93 %", "+61.15 %", "unchanged".
std::string change_text(const Change& c) { return render::ascii(render::change_cell_text(c)); }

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
    io::check_output_folder(folder, cli::solve_file_names());
    cli::check_estimate(cli::estimate_solve(problem.settings.states), options.max_output, "--states");
    fmt::print("equibal {}: balancing {} from {} (nu = {}, {} states)\n", EQUIBAL_VERSION,
               io::escaped(problem.mechanism.name), source_label(options.file), problem.settings.nu,
               problem.settings.states);
    std::fflush(stdout);

    const PreparedProblem prepared = prepare(problem);
    const BalancingResult result = balance(prepared, problem.settings.nu);
    const Solution solution = describe(prepared, result);
    print_solve_report(solution);

    const std::vector<io::OutputFile> files = cli::solve_files(solution);
    io::write_files(folder, files);
    print_written(folder, files);
    return 0;
}

// ---------------------------------------------------------------------------------------------------------
// plot

int run_plot(const PlotOptions& options) {
    // Every option was checked by the parser (cli/command_line.cpp) before anything is computed.
    render::require_fonts();

    const Problem problem = load_problem(options.file);
    const fs::path folder = output_folder(options.out, problem);
    cli::check_plot(options, problem.settings.states, folder);
    fmt::print("equibal {}: figures of {} from {} ({} preset, {} dpi)\n", EQUIBAL_VERSION, io::escaped(problem.mechanism.name),
               source_label(options.file), options.preset->name, options.dpi);
    std::fflush(stdout);

    const PreparedProblem prepared = prepare(problem);
    const Solution solution = describe(prepared, balance(prepared, problem.settings.nu));
    const std::vector<io::OutputFile> files = cli::plot_files(solution, options);
    io::write_files(folder, files);
    print_written(folder, files);
    return 0;
}

// ---------------------------------------------------------------------------------------------------------
// animate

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
    // Every option was checked by the parser (cli/command_line.cpp) before anything is computed.
    render::require_fonts();

    Problem problem = load_problem(options.file);
    io::apply_overrides(problem, options.nu, options.states);
    const fs::path folder = output_folder(options.out, problem);
    cli::check_animate(options, problem.settings.states, folder);
    fmt::print("equibal {}: animating {} from {} ({} frames of {}x{} at {} fps, GIF {} px wide)\n", EQUIBAL_VERSION,
               io::escaped(problem.mechanism.name), source_label(options.file), options.frames, options.width,
               options.height, options.fps, options.gif_width);
    std::fflush(stdout);
    // The transaction's staging folder holds each frame's PNG as soon as it is encoded, so that the frames
    // are not all held in memory (issue 14); it exists before the work, so a folder that cannot take it
    // fails now.
    io::OutputTransaction transaction(folder);
    transaction.scratch_folder();

    const PreparedProblem prepared = prepare(problem);
    const Solution solution = describe(prepared, balance(prepared, problem.settings.nu));

    const auto started = [](const render::FrameRenderer& renderer) {
        for (const std::string& failure : renderer.backend_failures()) fmt::print("could not start {}\n", failure);
        fmt::print("rendering with {}\n", renderer.context().description());
        std::fflush(stdout);
    };
    cli::AnimationWritten written;
    {
        ProgressReport report(options.quiet);
        written = cli::write_animation(transaction, solution, options, started, std::ref(report));
    }
    fmt::print("\nrendered and encoded {} frames in {:.2f} s\n", written.frames, written.seconds);
    fmt::print("wrote {} ... {}, {}, {} to {}\n", render::frame_file_name(0),
               render::frame_file_name(written.frames - 1), render::kMp4FileName, render::kGifFileName,
               io::escaped_path(folder.string()));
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
    io::check_output_folder(folder, cli::sweep_file_names());
    cli::check_estimate(cli::estimate_sweep(problem.settings.states, options.nu_steps), options.max_output,
                        "--nu-steps, --states");
    fmt::print("equibal {}: force-moment trade-off of {} from {} ({} values of nu, {} states)\n", EQUIBAL_VERSION,
               io::escaped(problem.mechanism.name), source_label(options.file), options.nu_steps,
               problem.settings.states);
    std::fflush(stdout);

    render::require_fonts();  // before the sweep: pareto.* needs the fonts
    const PreparedProblem prepared = prepare(problem);
    const std::vector<ParetoPoint> front = pareto_front(prepared, options.nu_steps);
    print_front(front);
    const ParetoPoint file_optimum = cli::file_optimum(prepared, front);

    const std::vector<io::OutputFile> files =
        cli::sweep_files(front, file_optimum, design_variable_names(problem.mechanism));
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

int run(int argc, char** argv) {
    render::gl::set_mesa_environment();  // here, before `run` starts its threads
    const cli::CommandLine cl = cli::parse_command_line(argc, argv);
    if (const std::string problem = render::source_date_problem(); !problem.empty()) io::warn(problem);
    switch (cl.command) {
        case cli::CommandLine::Command::none: return cl.exit_code;  // --help, --version
        case cli::CommandLine::Command::run: return cli::run_command(cl.run);
        case cli::CommandLine::Command::solve: return run_solve(cl.solve);
        case cli::CommandLine::Command::sweep: return run_sweep(cl.sweep);
        case cli::CommandLine::Command::plot: return run_plot(cl.plot);
        case cli::CommandLine::Command::animate: return run_animate(cl.animate);
    }
    return kExitFailure;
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
