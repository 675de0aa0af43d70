// Progress of long work (a training session): generation, gait, repeat, best score, ETA.
// ConsoleProgress draws one live status line on a terminal and turns into plain log lines when
// the output is not a terminal (a pipe, a log file).
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace gl::trainer {

struct Progress {
    int generation = 0, generations = 0;
    int gait = 0;  // session-wide index
    int gait_in_generation = 0, gaits_in_generation = 0;
    int repeat = 0, repeats = 0, attempt = 0;
    int trials_done = 0, trials_total = 0;  // valid trials (scored repeats) in the whole session
    bool have_best = false;
    double best_score = 0;
    int best_gait = 0;
    int interventions = -1;  // carries of the robot by hand so far this run (-1: not counted, not shown)
    // Camera frames dropped and late in this run's trials so far (TrialRecord; -1: not shown).
    int64_t frames_dropped = -1, frames_late = -1;
};

class ProgressReporter {
public:
    virtual ~ProgressReporter() = default;
    virtual void generation_planned(int /*generation*/, int /*gaits*/) {}
    virtual void trial_started(const Progress&) {}
    // Called after the attempt is committed to the journal.
    virtual void trial_finished(const Progress&, bool /*valid*/, double /*score*/, const std::string& /*reason*/) {}
    virtual void message(const std::string&) {}
};

class ConsoleProgress : public ProgressReporter {
public:
    // live = true draws a \r status line; default: live only if `out` is a terminal.
    explicit ConsoleProgress(std::FILE* out = stdout);
    ConsoleProgress(std::FILE* out, bool live);
    ~ConsoleProgress() override;

    void generation_planned(int generation, int gaits) override;
    void trial_started(const Progress& p) override;
    void trial_finished(const Progress& p, bool valid, double score, const std::string& reason) override;
    void message(const std::string& text) override;

    // "1h02m", "3m05s", "12s", "?" (for tests and other reporters).
    static std::string format_duration(double seconds);

private:
    std::string status(const Progress& p) const;
    double eta_s(const Progress& p) const;
    void end_live_line();

    std::FILE* out_;
    bool live_;
    bool line_open_ = false;
    int done_at_start_ = -1;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace gl::trainer
