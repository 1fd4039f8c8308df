#include "run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/estimate.hpp"
#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"
#include "io/paper_toml.hpp"  // generated: the paper's case, echoed in the report when no file is given
#include "io/results.hpp"
#include "render/animation/animation.hpp"
#include "render/animation/animation_encoders.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/numbers.hpp"
#include "render/report/report.hpp"
#include "render/report/report_html.hpp"
#include "render/report/report_pdf.hpp"
#include "render/plot/text.hpp"

namespace equibal::cli {

namespace {

namespace fs = std::filesystem;
using std::string;
using Clock = std::chrono::steady_clock;

string size_text(std::size_t bytes) {
    if (bytes >= 1000 * 1000) return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
    if (bytes >= 1000) return fmt::format("{:.0f} kB", static_cast<double>(bytes) / 1e3);
    return fmt::format("{} B", bytes);
}

string time_text(double seconds) {
    if (seconds < 0.01) return fmt::format("{:.1f} ms", seconds * 1e3);
    if (seconds < 1.0) return fmt::format("{:.0f} ms", seconds * 1e3);
    return fmt::format("{:.2f} s", seconds);
}

// One stage on the main thread: the hook, the progress, the timing (`work` calls progress.end()).
template <class Work>
void stage(Progress& progress, const StageHook& hook, std::string_view name, std::string_view doing, Work&& work) {
    progress.begin(name, doing);
    if (hook) hook(name);
    work();
}

// What the animation stage makes.
struct Animation {
    render::AnimationInfo info;
    render::AnimationMedia media;  // the MP4 and the poster, for report.html
    std::string gif;
    std::vector<std::string> frames_png;  // with --frames
    std::string backend;                  // which GL context drew it
    double seconds = 0.0;
};

// The defaults of equibal animate: 72 frames of 1280 x 720 at 24 fps.
render::AnimationInfo animation_info() {
    const render::FrameSettings frame;
    const render::EncoderSettings encoder;
    return {frame.frames, encoder.fps, frame.width, frame.height};
}

// Renders and encodes the animation (on its own thread: the GL context is current there). The poster is
// the pose of the mechanism's drawing (60 degrees), the key frames a quarter turn apart; both are rendered
// first, and the key frames handed over at once through `key_frames`, so that the PDF need not wait for
// the encoders.
Animation make_animation(const Solution& solution, bool png_frames, Progress& progress, const StageHook& hook,
                         std::promise<std::vector<render::KeyFrame>>& key_frames) {
    bool handed_over = false;
    try {
        const auto start = Clock::now();
        if (hook) hook("animation");
        render::FrameSettings frame_settings;
        std::unique_ptr<render::FrameRenderer> renderer;
        try {
            renderer = std::make_unique<render::FrameRenderer>(solution, frame_settings);
        } catch (const render::gl::ContextError& e) {
            throw std::runtime_error(
                fmt::format("animation: {} (equibal run --no-animation makes everything else)", e.what()));
        }
        Animation a;
        a.info = animation_info();
        const int frames = frame_settings.frames, width = frame_settings.width, height = frame_settings.height;
        const auto frame_at = [&](double degrees) {
            return static_cast<int>(std::lround(degrees / 360.0 * frames)) % frames;
        };
        std::vector<std::uint32_t> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
        renderer->render(frame_at(60.0), pixels.data());
        a.media.poster_png = render::encode_png({pixels.data(), width, height});
        std::vector<render::KeyFrame> keys;
        for (double degrees : {0.0, 90.0, 180.0, 270.0}) {
            const int k = frame_at(degrees);
            render::KeyFrame key;
            key.argb.resize(pixels.size());
            renderer->render(k, key.argb.data());
            key.width = width;
            key.height = height;
            key.crank_angle_deg = renderer->scene().crank_angle_deg(k);
            keys.push_back(std::move(key));
        }
        key_frames.set_value(std::move(keys));
        handed_over = true;

        render::EncoderSettings encoder_settings;
        encoder_settings.png_frames = png_frames;
        render::AnimationFiles made =
            render::render_animation(*renderer, encoder_settings, [&](const render::Progress& p) {
                progress.background_fraction(p.total > 0 ? 0.95 * (0.5 * p.rendered + 0.5 * p.encoded) / p.total : 0.0);
            });
        a.backend = renderer->context().description();
        a.media.mp4 = std::move(made.mp4);
        a.gif = std::move(made.gif);
        a.frames_png = std::move(made.frames);
        progress.background_fraction(1.0);
        a.seconds = std::chrono::duration<double>(Clock::now() - start).count();
        return a;
    } catch (...) {
        if (!handed_over) key_frames.set_exception(std::current_exception());  // the PDF must not wait for ever
        throw;
    }
}

}  // namespace

std::vector<string> planned_files(const RunOptions& options) {
    std::vector<string> names = {"results.json", "curves.csv", "pareto.csv"};
    std::vector<std::string_view> figures = render::kSolutionFigureNames;
    figures.push_back(render::kParetoFigureName);
    const std::vector<string> figure_files = render::file_names(figures, {});
    names.insert(names.end(), figure_files.begin(), figure_files.end());
    names.insert(names.end(), {"fig3.tex", "report.html", "report.pdf"});
    if (options.animation) names.insert(names.end(), {render::kMp4FileName, render::kGifFileName});
    return names;
}

namespace {

// With --frames, every frame of an earlier animation in frames/ is replaced or removed by the commit.
std::vector<io::StaleFiles> frames_of(const RunOptions& options) {
    if (!options.animation || !options.frames) return {};
    return {{render::kFramesFolder, render::is_frame_file_name}};
}

}  // namespace

RunSummary run(const RunOptions& options, Progress& progress, const StageHook& hook, const SolvedInput* solved) {
    RunSummary summary;
    // Every option is checked before anything is computed: bad input writes nothing.
    io::check_nu_steps(options.nu_steps);

    // read
    Problem problem;
    string input_text, font_css;
    stage(progress, hook, "read", "", [&] {
        if (solved) {
            problem = solved->problem;
            input_text = solved->input_text;
        } else if (options.file.empty()) {
            problem = io::paper_problem();
            input_text = string(io::kPaperToml);
        } else {
            problem = io::read_problem(options.file, &input_text);  // read once: the echo is what was computed
        }
        io::apply_overrides(problem, options.nu, options.states);
        summary.folder = options.out.empty() ? io::default_output_folder(problem) : fs::path(options.out);
        io::check_output_folder(summary.folder, planned_files(options), frames_of(options));
        check_estimate(estimate_run(problem.settings.states, options.nu_steps, options.animation,
                                    options.animation && options.frames),
                       options.max_output, "--states, --nu-steps", options.quiet);
        render::require_fonts();  // before any work: the figures and reports need Latin Modern
        font_css = render::latin_modern_font_faces();  // and report.html every face's file (the italic too)
        progress.end(solved ? solved->source : source_label(options.file));
    });
    summary.name = problem.mechanism.name;
    summary.source = solved ? solved->source : source_label(options.file);
    summary.nu = problem.settings.nu;
    summary.states = problem.settings.states;

    // solve
    std::optional<PreparedProblem> prepared;  // built in the stage (it has no empty state)
    Solution solution;
    stage(progress, hook, "solve", "balancing the mechanism", [&] {
        prepared.emplace(prepare(problem));  // the sweep needs it, solved or not
        solution = solved ? solved->solution : describe(*prepared, balance(*prepared, problem.settings.nu));
        progress.end(fmt::format(
            "{} evaluations, {}", solution.optimizer.evaluations,
            solution.optimizer.global.rfind("certified", 0) == 0 ? "certified global" : "not certified global"));
    });
    summary.torque_change = solution.summary.torque.peak_change;
    summary.force_x_change = solution.summary.force_x.peak_change;
    summary.force_y_change = solution.summary.force_y.peak_change;
    summary.global = solution.optimizer.global;

    // animation: on its own thread from here on, while the sweep, the figures and the PDF's first pages are
    // made here; the PDF's strip of key frames and report.html wait for it. Its exception, if any, comes out
    // of get(); a failure here first still waits for it (the future's destructor), so nothing outlives run().
    std::promise<std::vector<render::KeyFrame>> key_frames_promise;  // before the thread: it outlives it
    std::future<std::vector<render::KeyFrame>> key_frames = key_frames_promise.get_future();
    std::shared_future<Animation> animation;
    if (options.animation) {
        progress.background_begin("animation");
        animation = std::async(std::launch::async, make_animation, std::cref(solution), options.frames,
                               std::ref(progress), std::cref(hook), std::ref(key_frames_promise))
                        .share();
    }
    summary.animation = options.animation;

    // sweep
    std::vector<ParetoPoint> front;
    stage(progress, hook, "sweep", "sweeping nu from 0 to 1", [&] {
        front = pareto_front(*prepared, options.nu_steps);
        progress.end(fmt::format("{} values of nu", front.size()));
    });

    std::vector<io::OutputFile> files;
    files.push_back({"results.json", io::results_json(solution)});
    files.push_back({"curves.csv", io::curves_csv(solution)});
    files.push_back(
        {"pareto.csv", io::pareto_csv(front, design_variable_names(problem.mechanism))});

    // figures: everything `plot` and `sweep` draw, in every format
    std::vector<render::Figure> figures;
    std::map<string, render::HtmlFigure> svgs;
    stage(progress, hook, "figures", "drawing the figures", [&] {
        figures = render::solution_figures(solution);
        figures.push_back(render::pareto_figure(front, render::trade_off_point(solution)));
        std::vector<render::RenderedFile> rendered = render::render_all(figures, {}, render::kDefaultDpi, creator());
        for (render::RenderedFile& f : rendered) {
            const fs::path name(f.name);
            if (name.extension() == ".svg") {
                const string stem = name.stem().string();
                const auto figure = std::find_if(figures.begin(), figures.end(),
                                                 [&](const render::Figure& g) { return g.name == stem; });
                svgs[stem] = {render::inline_svg(f.content), figure != figures.end() ? figure->width_pt : 0.0};
            }
            files.push_back({std::move(f.name), std::move(f.content)});
        }
        files.push_back({"fig3.tex", render::fig3_tex(solution)});
        progress.end(
            fmt::format("{} figures, each as PDF, SVG and {} dpi PNG; fig3.tex", figures.size(), render::kDefaultDpi));
    });

    // reports
    double waited = 0.0;  // [s] the reports waited for the animation
    auto wait_for_animation = [&]() -> const Animation& {
        const auto start = Clock::now();
        while (animation.wait_for(std::chrono::milliseconds(60)) != std::future_status::ready) progress.tick();
        waited += std::chrono::duration<double>(Clock::now() - start).count();
        return animation.get();
    };
    stage(progress, hook, "reports", "writing the reports", [&] {
        render::ReportInputs inputs;
        inputs.solution = &solution;
        inputs.front = &front;
        inputs.input_label = summary.source;
        inputs.input_text = input_text;
        inputs.paper_case = io::is_paper_case(problem);
        inputs.version = EQUIBAL_VERSION;
        if (options.animation) inputs.animation = animation_info();
        const render::Report report = render::build_report(inputs);
        string pdf = render::report_pdf(report, figures, creator(), [&] {
            const auto start = Clock::now();
            while (key_frames.wait_for(std::chrono::milliseconds(60)) != std::future_status::ready) progress.tick();
            waited += std::chrono::duration<double>(Clock::now() - start).count();
            return key_frames.get();
        });
        render::HtmlAssets assets;
        assets.figures = std::move(svgs);
        assets.font_css = std::move(font_css);
        if (options.animation) assets.animation = &wait_for_animation().media;
        string html = render::report_html(report, assets);
        summary.html_bytes = html.size();
        summary.pdf_bytes = pdf.size();
        files.push_back({"report.html", std::move(html)});
        files.push_back({"report.pdf", std::move(pdf)});
        progress.end(fmt::format(
            "report.html ({}), report.pdf ({}){}", size_text(summary.html_bytes), size_text(summary.pdf_bytes),
            waited > 0.0005 ? fmt::format("; {} of it waiting for the animation", time_text(waited)) : ""));
    });

    std::size_t frame_count = 0;  // frames/frame_NNNN.png, with --frames
    if (options.animation) {
        const Animation& a = wait_for_animation();
        files.push_back({render::kMp4FileName, a.media.mp4});
        files.push_back({render::kGifFileName, a.gif});
        frame_count = a.frames_png.size();
        for (std::size_t k = 0; k < frame_count; ++k)
            files.push_back({render::frame_file_name(static_cast<int>(k)), a.frames_png[k]});
        progress.background_end(
            fmt::format("{} frames of {}x{} at {} fps ({}): animation.mp4, animation.gif{}", a.info.frames,
                        a.info.width, a.info.height, a.info.fps, a.backend, frame_count == 0 ? "" : ", frames/"),
            a.seconds);
    }

    // write: every file of the run in one transaction (io::write_files), all of them or none, so a failure
    // anywhere leaves the earlier outputs as they were.
    stage(progress, hook, "write", "writing the files", [&] {
        // Frames of an earlier, longer animation would pass for this one's: removed in the same locked commit.
        std::vector<io::StaleFiles> stale;
        if (frame_count > 0) stale.push_back({render::kFramesFolder, render::is_frame_file_name});
        io::write_files(summary.folder, files, stale);
        for (const io::OutputFile& f : files) {
            summary.files.push_back(f.name);
            summary.bytes += f.content.size();
        }
        progress.end(fmt::format("{} files, {}", summary.files.size(), size_text(summary.bytes)));
    });
    summary.stages = progress.times();
    summary.seconds = progress.total_seconds();
    return summary;
}

int run_command(const RunOptions& options) {
    // The bar's scale: the stages' usual shares of the run (the animation runs alongside the others).
    std::vector<std::pair<string, double>> weights = {{"read", 1},       {"solve", 1},    {"sweep", 1}, {"figures", 25},
                                                      {"animation", 50}, {"reports", 20}, {"write", 2}};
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
    fmt::print("equibal {}: run of {} from {} (nu = {}, {} states)\n\n", EQUIBAL_VERSION, io::escaped(s.name), s.source,
               s.nu, s.states);
    for (const StageTime& t : s.stages)
        fmt::print("  {:<10}{:>9}   {}{}\n", t.name, time_text(t.seconds), t.detail,
                   t.name == "animation" ? " (alongside sweep, figures and reports)" : "");
    fmt::print("  {:<10}{:>9}\n\n", "total", time_text(s.seconds));
    // "peak shaking torque reduced by 99.99 %, force x reduced by 65.93 %, force y increased by 61.15 %"
    fmt::print("peak shaking torque {}, force x {}, force y {}; {}\n\n",
               render::ascii(render::change_words(s.torque_change).phrase()),
               render::ascii(render::change_words(s.force_x_change).phrase()),
               render::ascii(render::change_words(s.force_y_change).phrase()),
               s.global.rfind("certified", 0) == 0 ? "the optimum is certified global"
                                                   : "the optimum is not certified global");

    // Where everything went, grouped.
    std::vector<string> figures;
    std::size_t frames = 0;
    for (const string& f : s.files) {
        const fs::path p(f);
        if (p.extension() == ".svg") figures.push_back(p.stem().string());
        if (f.rfind("frames/", 0) == 0) ++frames;
    }
    string list;
    for (const string& f : figures) list += (list.empty() ? "" : ", ") + f;
    fmt::print("wrote {} files ({}) to {}/\n", s.files.size(), size_text(s.bytes), io::escaped_path(s.folder.string()));
    fmt::print("  report.html          the report, self-contained: open it in a browser (it loads nothing)\n");
    fmt::print("  report.pdf           the same on A4 pages\n");
    fmt::print("  results.json         every result; curves.csv and pareto.csv: the curves and the sweep\n");
    fmt::print("  *.pdf, *.svg, *.png  {} figures: {}; and fig3.tex\n", figures.size(), list);
    if (s.animation)
        fmt::print("  animation.mp4, .gif  both designs over one turn{}\n",
                   frames > 0 ? fmt::format("; frames/: its {} frames as PNG", frames) : string());
    std::error_code ignored;
    if (!s.animation && (fs::exists(s.folder / render::kMp4FileName, ignored) ||
                         fs::exists(s.folder / render::kGifFileName, ignored)))
        fmt::print("  (animation.mp4, .gif and frames/ there are from an earlier run, not of these results)\n");
    fmt::print("\nopen {}\n", io::escaped_path(html.string()));
    return 0;
}

}  // namespace equibal::cli
