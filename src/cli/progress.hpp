#pragma once
// Progress and timing of the stages of `equibal run`, on stderr: a bar redrawn in place when stderr is a
// terminal, one plain line per stage otherwise (a log, CI), nothing with --quiet. Every stage is timed
// whatever the mode, for the summary on stdout.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace equibal::cli {

struct StageTime {
    std::string name;    // "solve", "figures", ...
    std::string detail;  // what it made: "11 figures, each as PDF, SVG and PNG"
    double seconds = 0.0;
};

class Progress {
public:
    enum class Mode { Bar, Lines, Quiet };
    // Bar when `stream` is a terminal, Lines otherwise; Quiet when asked.
    static Mode mode_for(bool quiet, std::FILE* stream = stderr);

    // `stages`: every stage's name with its expected share of the run's time (the bar's scale).
    Progress(Mode mode, std::vector<std::pair<std::string, double>> stages, std::FILE* stream = stderr);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // "drawing the figures"; an empty `doing` prints no line (reading the input: a bad input's message is then
    // the only line on stderr).
    void begin(std::string_view stage, std::string_view doing);
    void fraction(double done);              // of the current stage, in [0, 1]
    void end(std::string_view detail = "");  // the stage is done
    // A stage that runs on another thread alongside the others (the animation): its share of the bar moves
    // with background_fraction(), which any thread may call; the main thread records its time at the end.
    void background_begin(std::string_view stage);
    void background_fraction(double done);
    void background_end(std::string_view detail, double seconds);
    // Redraws the bar if it is due (the main thread, while it waits).
    void tick() { draw(false); }

    // Clears the bar (after the last stage, or when the run fails).
    void close();

    const std::vector<StageTime>& times() const { return times_; }
    double total_seconds() const;

private:
    void draw(bool force);
    double weight_before(std::string_view stage) const;
    double weight_of(std::string_view stage) const;

    Mode mode_;
    std::FILE* stream_;
    std::vector<std::pair<std::string, double>> stages_;
    double total_weight_ = 0.0;
    std::string current_, doing_;
    double fraction_ = 0.0;
    std::chrono::steady_clock::time_point run_start_, stage_start_, last_draw_;
    std::vector<StageTime> times_;
    bool drawn_ = false;
    std::string background_;
    std::atomic<double> background_done_{0.0};
};

}  // namespace equibal::cli
