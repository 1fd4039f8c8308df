#include "run.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/paper_toml.hpp"  // generated: the paper's case, echoed in the report when no file is given
#include "io/results.hpp"
#include "render/figures.hpp"
#include "render/report.hpp"
#include "render/report_html.hpp"
#include "render/report_pdf.hpp"
#include "render/text.hpp"

namespace equibal::cli {

namespace {

namespace fs = std::filesystem;
using std::string;

string creator() { return string("equibal ") + EQUIBAL_VERSION; }

string read_text(const string& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in.good() && !in.eof()) throw io::InputError(file + ": cannot be read");
    return std::move(text).str();
}

// The paper's case whatever the file's name or the triangles' orientation (which changes no result): then
// the report shows the paper's reported values beside ours.
bool is_paper_case(const Problem& p) {
    const Problem paper = io::paper_problem();
    const Mechanism &a = p.mechanism, &b = paper.mechanism;
    return a.crank_length == b.crank_length && a.coupler_length == b.coupler_length && a.crank_pivot == b.crank_pivot &&
           a.slider_line_point == b.slider_line_point && a.slide_unit().isApprox(b.slide_unit(), 1e-15) &&
           a.speed_rpm == b.speed_rpm && a.crank_mass == b.crank_mass && a.coupler_mass == b.coupler_mass &&
           a.slider_mass == b.slider_mass && p.design.initial == paper.design.initial &&
           p.design.lower == paper.design.lower && p.design.upper == paper.design.upper &&
           p.settings.nu == paper.settings.nu && p.settings.states == paper.settings.states;
}

string size_text(std::size_t bytes) {
    if (bytes >= 1000 * 1000) return fmt::format("{:.1f} MB", bytes / 1e6);
    if (bytes >= 1000) return fmt::format("{:.0f} kB", bytes / 1e3);
    return fmt::format("{} B", bytes);
}

string time_text(double seconds) {
    if (seconds < 0.01) return fmt::format("{:.1f} ms", seconds * 1e3);
    if (seconds < 1.0) return fmt::format("{:.0f} ms", seconds * 1e3);
    return fmt::format("{:.2f} s", seconds);
}

// One stage: the hook, the progress, the timing.
template <class Work>
auto stage(Progress& progress, const StageHook& hook, std::string_view name, std::string_view doing, Work&& work) {
    progress.begin(name, doing);
    if (hook) hook(name);
    return work();
}

}  // namespace

RunSummary run(const RunOptions& options, Progress& progress, const StageHook& hook) {
    RunSummary summary;
    // Every option is checked before anything is computed: bad input writes nothing.
    io::check_nu_steps(options.nu_steps);

    // read
    Problem problem;
    string input_text;
    stage(progress, hook, "read", "reading the mechanism", [&] {
        problem = options.file.empty() ? io::paper_problem() : io::read_problem(options.file);
        io::apply_overrides(problem, options.nu, options.states);
        input_text = options.file.empty() ? string(io::kPaperToml) : read_text(options.file);
        summary.folder = options.out.empty() ? io::default_output_folder(problem) : fs::path(options.out);
        io::check_output_folder(summary.folder);
        render::require_fonts();  // before any work: the figures and reports need Latin Modern
        progress.end(options.file.empty() ? "the paper's case (embedded)" : options.file);
    });
    summary.name = problem.mechanism.name;
    summary.source = options.file.empty() ? "the paper's case (embedded)" : options.file;
    summary.nu = problem.settings.nu;
    summary.states = problem.settings.states;

    // solve
    std::optional<PreparedProblem> prepared;  // built in the stage (it has no empty state)
    Solution solution;
    stage(progress, hook, "solve", "balancing the mechanism", [&] {
        prepared.emplace(prepare(problem));
        solution = describe(*prepared, balance(*prepared, problem.settings.nu));
        progress.end(fmt::format("{} evaluations, {}", solution.optimizer.evaluations,
                                 solution.optimizer.global.rfind("certified", 0) == 0 ? "certified global"
                                                                                      : "not certified global"));
    });
    summary.torque_reduction = solution.reduction_percent.torque;
    summary.force_x_reduction = solution.reduction_percent.force_x;
    summary.force_y_reduction = solution.reduction_percent.force_y;
    summary.global = solution.optimizer.global;

    // sweep
    std::vector<ParetoPoint> front;
    stage(progress, hook, "sweep", "sweeping nu from 0 to 1", [&] {
        front = pareto_front(*prepared, options.nu_steps);
        progress.end(fmt::format("{} values of nu", front.size()));
    });

    std::vector<io::OutputFile> files;
    files.push_back({"results.json", io::results_json(solution)});
    files.push_back({"curves.csv", io::curves_csv(solution)});
    files.push_back({"pareto.csv", io::pareto_csv(front, std::vector<string>(kDesignNames.begin(), kDesignNames.end()))});

    // figures: everything `plot` and `sweep` draw, in every format
    std::vector<render::Figure> figures;
    std::map<string, render::HtmlFigure> svgs;
    stage(progress, hook, "figures", "drawing the figures", [&] {
        figures = render::solution_figures(solution);
        figures.push_back(render::pareto_figure(front, problem.settings.nu));
        std::vector<render::RenderedFile> rendered = render::render_all(figures, {}, render::kDefaultDpi, creator());
        for (render::RenderedFile& f : rendered) {
            const fs::path name(f.name);
            if (name.extension() == ".svg") {
                const string stem = name.stem().string();
                const auto figure = std::find_if(figures.begin(), figures.end(), [&](const render::Figure& g) { return g.name == stem; });
                svgs[stem] = {render::inline_svg(f.content), figure != figures.end() ? figure->width_pt : 0.0};
            }
            files.push_back({std::move(f.name), std::move(f.content)});
        }
        files.push_back({"fig3.tex", render::fig3_tex(solution)});
        progress.end(fmt::format("{} figures, each as PDF, SVG and {} dpi PNG; fig3.tex", figures.size(), render::kDefaultDpi));
    });

    // animation: not yet wired (the animation library is on its own branch); the reports say so.
    std::optional<render::ReportAnimation> animation;
    stage(progress, hook, "animation", "animating", [&] { progress.end("not made in this build"); });
    summary.animation = animation.has_value();

    // reports
    stage(progress, hook, "reports", "writing the reports", [&] {
        render::ReportInputs inputs;
        inputs.solution = &solution;
        inputs.front = &front;
        inputs.input_label = summary.source;
        inputs.input_text = input_text;
        inputs.paper_case = is_paper_case(problem);
        inputs.version = EQUIBAL_VERSION;
        inputs.animation = animation;
        const render::Report report = render::build_report(inputs);
        render::HtmlAssets assets;
        assets.figures = std::move(svgs);
        assets.font_css = render::latin_modern_font_faces();
        string html = render::report_html(report, assets);
        string pdf = render::report_pdf(report, figures, creator());
        summary.html_bytes = html.size();
        summary.pdf_bytes = pdf.size();
        files.push_back({"report.html", std::move(html)});
        files.push_back({"report.pdf", std::move(pdf)});
        progress.end(fmt::format("report.html ({}), report.pdf ({})", size_text(summary.html_bytes), size_text(summary.pdf_bytes)));
    });

    // write: all files or none
    stage(progress, hook, "write", "writing the files", [&] {
        io::write_files(summary.folder, files);
        for (const io::OutputFile& f : files) {
            summary.files.push_back(f.name);
            summary.bytes += f.content.size();
        }
        progress.end(fmt::format("{} files, {}", files.size(), size_text(summary.bytes)));
    });
    summary.stages = progress.times();
    summary.seconds = progress.total_seconds();
    return summary;
}

int run_command(const RunOptions& options) {
    std::vector<std::pair<string, double>> weights = {{"read", 1},     {"solve", 1},     {"sweep", 1}, {"figures", 40},
                                                      {"animation", 35}, {"reports", 18}, {"write", 4}};
    RunSummary s;
    {
        Progress progress(Progress::mode_for(options.quiet), std::move(weights));
        try {
            s = run(options, progress);
        } catch (...) {
            progress.close();
            throw;
        }
        progress.close();
    }
    const fs::path html = s.folder / "report.html", pdf = s.folder / "report.pdf";
    if (options.quiet) {
        fmt::print("{}\n{}\n", html.string(), pdf.string());
        return 0;
    }
    fmt::print("equibal {}: run of {} from {} (nu = {}, {} states)\n\n", EQUIBAL_VERSION, s.name, s.source, s.nu, s.states);
    for (const StageTime& t : s.stages) fmt::print("  {:<10}{:>9}   {}\n", t.name, time_text(t.seconds), t.detail);
    fmt::print("  {:<10}{:>9}\n\n", "total", time_text(s.seconds));
    fmt::print("peak shaking reduced by {} (torque), {} (force x), {} (force y); {}\n\n",
               render::format_percent(s.torque_reduction), render::format_percent(s.force_x_reduction),
               render::format_percent(s.force_y_reduction),
               s.global.rfind("certified", 0) == 0 ? "the optimum is certified global" : "the optimum is not certified global");

    // Where everything went, grouped.
    std::vector<string> figures;
    for (const string& f : s.files) {
        const fs::path p(f);
        if (p.extension() == ".svg") figures.push_back(p.stem().string());
    }
    fmt::print("wrote {} files ({}) to {}/\n", s.files.size(), size_text(s.bytes), s.folder.string());
    fmt::print("  report.html            the report, self-contained (open it in a browser; it loads nothing)\n");
    fmt::print("  report.pdf             the same on A4 pages\n");
    fmt::print("  results.json           every result; curves.csv, pareto.csv: the curves and the sweep\n");
    string list;
    for (const string& f : figures) list += (list.empty() ? "" : ", ") + f;
    fmt::print("  <figure>.pdf/.svg/.png {} figures: {}; fig3.tex\n", figures.size(), list);
    if (!s.animation) fmt::print("  (no animation in this build)\n");
    fmt::print("\nopen {}\n", html.string());
    return 0;
}

}  // namespace equibal::cli
