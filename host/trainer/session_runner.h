// The training session loop (spec §6-7): plans each generation from the archive, runs every
// gait `repeats` times through the TrialRunner, journals each generation plan and each trial
// attempt as it happens, and resumes from whatever the journal holds (the journal is the
// truth: planned generations and their RNG state are replayed, valid repeats are never rerun).
// An invalid attempt is retried up to max_retries times in this run; beyond that the session
// stops with SessionStalled (the hardware needs a human), and a later resume continues there.
// With a FaultSupervisor (set_supervisor) faults pause the session instead: it checks the rig
// before each trial, classifies each attempt before it is journaled, and a repeat that keeps
// failing pauses instead of throwing SessionStalled.
#pragma once
#include <atomic>
#include <stdexcept>
#include <string>
#include "config/session_config.h"
#include "trainer/fault_supervisor.h"
#include "trainer/journal.h"
#include "trainer/progress.h"
#include "trainer/robot_interface.h"
#include "trainer/trial_hooks.h"
#include "vision/pose_stream.h"

namespace gl::trainer {

class SessionStalled : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct SessionSummary {
    bool complete = false;      // all generations done (false: stop requested)
    int gaits = 0;              // gaits planned so far
    int valid_trials = 0;       // scored repeats in the journal
    int attempts_this_run = 0;  // attempts made by this run (valid or not)
    int best_gait = 0;          // 0 when nothing is scored yet
    double best_score = 0;
    Genes best_genes;
    HookCounts hooks;  // this run's interventions, homing walks, boundary ends (with hooks set)
};

class SessionRunner {
public:
    SessionRunner(const config::SessionConfig& cfg, TrialRobot& robot, vision::PoseStream& poses, Journal& journal,
                  ProgressReporter& progress);

    // Runs until every generation is done or stop is requested; safe to call on a fresh or on
    // a partly filled journal. Throws SessionStalled, JournalError, or what the robot throws
    // besides TrialFailure.
    SessionSummary run();

    // Asks run() to return after the current trial (e.g. from a SIGINT handler: lock-free); a
    // paused session returns at once.
    void request_stop() {
        stop_.store(true);
        if (FaultSupervisor* s = supervisor_.load()) s->request_stop();
    }

    // Fault handling (fault_supervisor.h); null (the default): faults are retried, then SessionStalled.
    void set_supervisor(FaultSupervisor* s) { supervisor_.store(s); }
    // Called around every trial (homing, planning, interventions; trainer/trial_hooks.h); may be null.
    void set_hooks(TrialHooks* hooks) { hooks_ = hooks; }

private:
    config::SessionConfig cfg_;
    TrialRobot& robot_;
    vision::PoseStream& poses_;
    Journal& journal_;
    ProgressReporter& progress_;
    std::atomic<bool> stop_{false};
    std::atomic<FaultSupervisor*> supervisor_{nullptr};
    TrialHooks* hooks_ = nullptr;
};

// Mean score per gait over its valid repeats, for gaits with all `repeats` repeats scored.
std::vector<ScoredGait> scored_gaits(const std::vector<JournalGait>& gaits, const std::vector<JournalTrial>& trials,
                                     int repeats);

}  // namespace gl::trainer
