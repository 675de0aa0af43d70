#include "trainer/progress.h"
#include <unistd.h>
#include <cmath>
#include "trainer/plain_number.h"

namespace gl::trainer {

ConsoleProgress::ConsoleProgress(std::FILE* out) : ConsoleProgress(out, isatty(fileno(out)) != 0) {}
ConsoleProgress::ConsoleProgress(std::FILE* out, bool live)
    : out_(out), live_(live), start_(std::chrono::steady_clock::now()) {}
ConsoleProgress::~ConsoleProgress() { end_live_line(); }

std::string ConsoleProgress::format_duration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    long t = std::lround(s);
    char buf[32];
    if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
    else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    else std::snprintf(buf, sizeof buf, "%lds", t);
    return buf;
}

double ConsoleProgress::eta_s(const Progress& p) const {
    // Rate measured over this process's own trials (a resumed session starts its clock anew).
    const int done_here = p.trials_done - done_at_start_;
    if (done_at_start_ < 0 || done_here <= 0) return NAN;
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return elapsed / done_here * (p.trials_total - p.trials_done);
}

std::string ConsoleProgress::status(const Progress& p) const {
    char buf[400];
    std::string frames;
    if (p.frames_dropped >= 0)
        frames = "  frames dropped " + std::to_string(p.frames_dropped) + " late " + std::to_string(p.frames_late);
    std::snprintf(
        buf, sizeof buf, "gen %d/%d  gait %d (%d/%d)  repeat %d/%d%s  trials %d/%d  best %s%s%s  ETA %s", p.generation,
        p.generations, p.gait, p.gait_in_generation, p.gaits_in_generation, p.repeat, p.repeats,
        p.attempt > 1 ? (" try " + std::to_string(p.attempt)).c_str() : "", p.trials_done, p.trials_total,
        p.have_best ? (plain_number(p.best_score, 4) + " (gait " + std::to_string(p.best_gait) + ")").c_str() : "-",
        p.interventions >= 0 ? ("  interventions " + std::to_string(p.interventions)).c_str() : "", frames.c_str(),
        format_duration(eta_s(p)).c_str());
    return buf;
}

void ConsoleProgress::end_live_line() {
    if (line_open_) std::fputc('\n', out_);
    line_open_ = false;
    std::fflush(out_);
}

void ConsoleProgress::generation_planned(int generation, int gaits) {
    message("generation " + std::to_string(generation) + ": " + std::to_string(gaits) + " new gaits planned");
}

void ConsoleProgress::trial_started(const Progress& p) {
    if (done_at_start_ < 0) {
        done_at_start_ = p.trials_done;
        start_ = std::chrono::steady_clock::now();
    }
    if (live_) {
        std::fprintf(out_, "\r\033[K%s", status(p).c_str());
        line_open_ = true;
        std::fflush(out_);
    }
}

void ConsoleProgress::trial_finished(const Progress& p, bool valid, double score, const std::string& reason) {
    if (live_ && valid) return;  // the live line shows it; only failures deserve a log line
    std::string line = status(p) + (valid ? "  score " + plain_number(score, 4) : "  INVALID: " + reason);
    message(line);
}

void ConsoleProgress::message(const std::string& text) {
    end_live_line();
    std::fprintf(out_, "%s\n", text.c_str());
    std::fflush(out_);
}

}  // namespace gl::trainer
