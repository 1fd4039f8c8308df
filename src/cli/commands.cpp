#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/estimate.hpp"
#include "io/messages.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/text.hpp"

namespace equibal::cli {

ParetoPoint file_optimum(const PreparedProblem& prepared, const std::vector<ParetoPoint>& front) {
    const auto in_sweep = std::find_if(front.begin(), front.end(), [&](const ParetoPoint& p) {
        return std::abs(p.nu - prepared.problem.settings.nu) < 1e-12;
    });
    return in_sweep != front.end() ? *in_sweep : pareto_front(prepared, 1).front();
}

std::string creator() { return std::string("equibal ") + EQUIBAL_VERSION; }

std::vector<std::string> sweep_file_names() {
    std::vector<std::string> names = render::file_names({render::kParetoFigureName}, {});
    names.insert(names.begin(), "pareto.csv");
    return names;
}

std::vector<io::OutputFile> sweep_files(const std::vector<ParetoPoint>& front, const ParetoPoint& file_optimum,
                                        const std::vector<std::string>& design_names) {
    std::vector<io::OutputFile> files = {{"pareto.csv", io::pareto_csv(front, design_names)}};
    for (render::RenderedFile& r :
         render::render_all({render::pareto_figure(front, file_optimum)}, {}, render::kDefaultDpi, creator()))
        files.push_back({std::move(r.name), std::move(r.content)});
    return files;
}

std::string source_label(const std::string& file) {
    if (file.empty()) return "the paper's case (embedded)";
    return file == "-" ? "standard input" : io::escaped_path(file);
}

std::vector<io::OutputFile> solve_files(const Solution& solution) {
    return {{"results.json", io::results_json(solution)}, {"curves.csv", io::curves_csv(solution)}};
}

std::vector<std::string> solve_file_names() { return {"results.json", "curves.csv"}; }

void check_plot(const PlotOptions& options, int states, const std::filesystem::path& folder) {
    render::require_fonts();
    const render::Formats& formats = options.formats;
    std::vector<std::string> names = render::file_names(render::kSolutionFigureNames, formats);
    names.insert(names.end(), {"fig3.tex", "curves.csv"});
    io::check_output_folder(folder, names);
    Estimate estimate = estimate_figures(states, options.dpi, formats.pdf, formats.svg, formats.png) +
                        estimate_solve(states, false);
    estimate.bytes += 174.0 * states;  // curves.csv
    check_estimate(estimate, options.max_output, "--dpi, --format or the file's states");
}

std::vector<io::OutputFile> plot_files(const Solution& solution, const PlotOptions& options) {
    const render::FigureOptions figure_options{*options.preset, options.pose_deg};
    std::vector<io::OutputFile> files;
    for (render::RenderedFile& r : render::render_all(render::solution_figures(solution, figure_options),
                                                      options.formats, options.dpi, creator()))
        files.push_back({std::move(r.name), std::move(r.content)});
    // fig3.tex typesets Fig. 3 from curves.csv: both go beside the figures.
    files.push_back({"fig3.tex", render::fig3_tex(solution, *options.preset)});
    files.push_back({"curves.csv", io::curves_csv(solution)});
    return files;
}

void check_animate(const AnimateOptions& options, int states, const std::filesystem::path& folder) {
    render::require_fonts();
    io::check_output_folder(folder, {render::kMp4FileName, render::kGifFileName},
                            {{render::kFramesFolder, render::is_frame_file_name}});
    check_estimate(estimate_animation(options.frames, options.width, options.height, options.gif_width, true) +
                       estimate_solve(states, false),
                   options.max_output, "--frames, --resolution, --gif-width", options.quiet);
}

AnimationWritten write_animation(io::OutputTransaction& transaction, const Solution& solution,
                                 const AnimateOptions& options,
                                 const std::function<void(const render::FrameRenderer&)>& started,
                                 const render::ProgressCallback& progress) {
    render::FrameSettings frame_settings;
    frame_settings.frames = options.frames;
    frame_settings.width = options.width;
    frame_settings.height = options.height;
    frame_settings.backend = options.backend;
    std::unique_ptr<render::FrameRenderer> renderer;
    try {
        renderer = std::make_unique<render::FrameRenderer>(solution, frame_settings);
    } catch (const render::gl::ContextError& e) {
        throw std::runtime_error(fmt::format("--gl {}: {}", options.gl, e.what()));
    }
    if (started) started(*renderer);

    render::EncoderSettings encoder_settings;
    encoder_settings.fps = options.fps;
    encoder_settings.gif_width = options.gif_width;
    AnimationWritten written;
    encoder_settings.png_sink = [&](int k, std::string png) {
        transaction.add(render::frame_file_name(k), png);
        ++written.frames;
    };
    const auto start = std::chrono::steady_clock::now();
    const render::AnimationFiles animation = render::render_animation(*renderer, encoder_settings, progress);
    written.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    renderer.reset();

    // The frames under frames/ (staged as they came) and the videos beside them: one transaction, all of them
    // or none. Frames of an earlier, longer run would pass for this one's: they go in the same locked commit,
    // so that a concurrent run's frames are never mixed with ours.
    transaction.add(render::kMp4FileName, animation.mp4);
    transaction.add(render::kGifFileName, animation.gif);
    transaction.remove_stale(render::kFramesFolder, render::is_frame_file_name);
    transaction.commit();
    return written;
}

}  // namespace equibal::cli
