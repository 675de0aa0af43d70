// Test helper for the kill/resume tests: runs a training session in DIR against the analytic
// robot model (trainer/analytic_robot.h), creating DIR/journal.sqlite from --session or resuming it,
// and writes DIR/trials.csv when done. The --kill-* options make the process SIGKILL itself at
// a chosen point, so tests can reproduce crashes at exact places:
//   --kill-after-trials K   right after the K-th attempt of this run was committed
//   --kill-mid-trial K      inside the K-th attempt of this run, before its commit
//   --kill-after-plan G     right after generation G's plan was committed
// Exit status: 0 done, 1 error (message on stderr).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include "config/session_file.h"
#include "trainer/csv_export.h"
#include "trainer/journal.h"
#include "trainer/session_runner.h"
#include "trainer/analytic_robot.h"

using namespace gl::trainer;

namespace {

int kill_after_trials = -1, kill_mid_trial = -1, kill_after_plan = -1;

class KillingRobot : public AnalyticRobot {
public:
    using AnalyticRobot::AnalyticRobot;
    TrialOutcome wait_trial_done(double timeout_s) override {
        if (++started_ == kill_mid_trial) std::raise(SIGKILL);
        return AnalyticRobot::wait_trial_done(timeout_s);
    }
private:
    int started_ = 0;
};

class KillingProgress : public ProgressReporter {
public:
    void generation_planned(int generation, int) override {
        if (generation == kill_after_plan) std::raise(SIGKILL);
    }
    void trial_finished(const Progress&, bool, double, const std::string&) override {
        if (++finished_ == kill_after_trials) std::raise(SIGKILL);
    }
private:
    int finished_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
    std::string dir, session;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(1);
            }
            return argv[++i];
        };
        if (a == "--session") session = value();
        else if (a == "--kill-after-trials") kill_after_trials = std::stoi(value());
        else if (a == "--kill-mid-trial") kill_mid_trial = std::stoi(value());
        else if (a == "--kill-after-plan") kill_after_plan = std::stoi(value());
        else if (dir.empty()) dir = a;
        else {
            std::fprintf(stderr, "unexpected argument %s\n", a.c_str());
            return 1;
        }
    }
    if (dir.empty()) {
        std::fprintf(stderr, "usage: killable_session DIR [--session FILE] [--kill-...]\n");
        return 1;
    }
    try {
        std::filesystem::create_directories(dir);
        const std::string jpath = dir + "/journal.sqlite";
        Journal journal = std::filesystem::exists(jpath)
                              ? Journal::open(jpath)
                              : Journal::create(jpath, gl::config::read_text_file(session), session);
        auto cfg = gl::config::load_session_text(journal.session_text(), journal.session_source());
        AnalyticRobotOptions opt;
        opt.fail_one_in = 4;
        KillingRobot robot(opt);
        KillingProgress progress;
        SessionRunner runner(cfg, robot, robot, journal, progress);
        SessionSummary s = runner.run();
        export_trials_csv(journal, dir + "/trials.csv");
        std::printf("complete=%d gaits=%d valid=%d attempts=%d best=%d\n", s.complete, s.gaits, s.valid_trials,
                    s.attempts_this_run, s.best_gait);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "killable_session: %s\n", e.what());
        return 1;
    }
    return 0;
}
