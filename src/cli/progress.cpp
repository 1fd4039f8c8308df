#include "progress.hpp"

#include <algorithm>

#include <unistd.h>

#include <fmt/format.h>

namespace equibal::cli {

namespace {
using Clock = std::chrono::steady_clock;
constexpr int kBarWidth = 24;
constexpr auto kRedrawInterval = std::chrono::milliseconds(60);  // a terminal need not redraw at every frame
}  // namespace

Progress::Mode Progress::mode_for(bool quiet, std::FILE* stream) {
    if (quiet) return Mode::Quiet;
    return isatty(fileno(stream)) == 1 ? Mode::Bar : Mode::Lines;
}

Progress::Progress(Mode mode, std::vector<std::pair<std::string, double>> stages, std::FILE* stream)
    : mode_(mode), stream_(stream), stages_(std::move(stages)), run_start_(Clock::now()), stage_start_(run_start_) {
    for (const auto& [name, weight] : stages_) total_weight_ += weight;
}

Progress::~Progress() { close(); }

double Progress::weight_before(std::string_view stage) const {
    double sum = 0.0;
    for (const auto& [name, weight] : stages_) {
        if (name == stage) break;
        sum += weight;
    }
    return sum;
}

double Progress::weight_of(std::string_view stage) const {
    for (const auto& [name, weight] : stages_)
        if (name == stage) return weight;
    return 0.0;
}

void Progress::begin(std::string_view stage, std::string_view doing) {
    current_ = stage;
    doing_ = doing;
    fraction_ = 0.0;
    stage_start_ = Clock::now();
    if (mode_ == Mode::Lines && !doing.empty()) {
        fmt::print(stream_, "equibal: {}\n", doing);
        std::fflush(stream_);
    }
    draw(true);
}

void Progress::fraction(double done) {
    fraction_ = std::clamp(done, 0.0, 1.0);
    draw(false);
}

void Progress::end(std::string_view detail) {
    const double seconds = std::chrono::duration<double>(Clock::now() - stage_start_).count();
    times_.push_back({current_, std::string(detail), seconds});
    fraction_ = 1.0;
    draw(true);
}

void Progress::close() {
    if (mode_ == Mode::Bar && drawn_) {
        fmt::print(stream_, "\r\033[K");  // the bar's line, cleared: the summary on stdout follows
        std::fflush(stream_);
        drawn_ = false;
    }
}

void Progress::background_begin(std::string_view stage) {
    background_ = stage;
    background_done_ = 0.0;
}

void Progress::background_fraction(double done) { background_done_ = std::clamp(done, 0.0, 1.0); }

void Progress::background_end(std::string_view detail, double seconds) {
    times_.push_back({background_, std::string(detail), seconds});
    background_done_ = 1.0;
    draw(true);
}

double Progress::total_seconds() const { return std::chrono::duration<double>(Clock::now() - run_start_).count(); }

void Progress::draw(bool force) {
    if (mode_ != Mode::Bar) return;
    const auto now = Clock::now();
    if (!force && now - last_draw_ < kRedrawInterval) return;
    last_draw_ = now;
    // The stages before the current one are done, the current one by its fraction; the background stage
    // (left out of that order) by its own.
    const double background = background_.empty() ? 0.0 : background_done_ * weight_of(background_);
    const double before =
        weight_before(current_) -
        (!background_.empty() && weight_before(background_) < weight_before(current_) ? weight_of(background_) : 0.0);
    const double done =
        total_weight_ > 0.0 ? (before + fraction_ * weight_of(current_) + background) / total_weight_ : 0.0;
    const int filled = std::clamp(static_cast<int>(done * kBarWidth + 0.5), 0, kBarWidth);
    const bool animating = !background_.empty() && background_done_ < 1.0;
    fmt::print(stream_, "\r\033[K[{}{}] {:3.0f} %  {}{}", std::string(static_cast<std::size_t>(filled), '#'),
               std::string(static_cast<std::size_t>(kBarWidth - filled), '.'), 100.0 * done, doing_,
               animating ? fmt::format(" ({} {:.0f} %)", background_, 100.0 * background_done_.load()) : std::string());
    std::fflush(stream_);
    drawn_ = true;
}

}  // namespace equibal::cli
