// Faults pause the session, they never score and never end it (issue 14 items 5-7,
// docs/faults.md). The SessionRunner calls the supervisor around every attempt:
//   before_trial   the operator's requests, a pause the last attempt asked for, then the rig
//                  checks (camera frames and the LED, the board, the battery); while a
//                  condition holds the session is paused: servos released, journaled, the
//                  status file and the notification command told, the condition checked again
//                  with back-off until it clears or the operator resumes; false = stop.
//   after_trial    classifies the attempt (fault_policy.h) before it is journaled; a fault
//                  is never scored.
//   trial_committed journals the fault with the trial's id and schedules its pause.
// Everything it waits on goes through the Clock, so tests run hours of pause in no time.
#pragma once
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include "config/session_config.h"
#include "trainer/battery_monitor.h"
#include "trainer/fault_policy.h"
#include "trainer/journal.h"
#include "trainer/pause_control.h"
#include "trainer/progress.h"
#include "trainer/rig_probe.h"
#include "trainer/session_clock.h"
#include "trainer/session_status.h"
#include "vision/pose_stream.h"

namespace gl::trainer {

struct SupervisorParts {
    Clock* clock = nullptr;              // required
    RigProbe* probe = nullptr;           // null: no board or battery checks, nothing to release
    OperatorControl* control = nullptr;  // null: only request_stop() and the conditions
    SessionObserver* observer = nullptr;
    ProgressReporter* progress = nullptr;  // a line per fault, pause and resume
    double poll_s = 1;                     // how often a paused session polls the operator control
};

class FaultSupervisor {
public:
    FaultSupervisor(const config::SessionConfig& cfg, Journal& journal, vision::PoseStream& poses,
                    SupervisorParts parts);

    bool before_trial(const Progress& p, const TrialLabel& label);
    void after_trial(TrialRecord& rec);
    // A homing or probe walk moved the robot before this attempt (FaultPolicy::robot_walked).
    void robot_walked() { policy_.robot_walked(); }
    void trial_committed(const TrialRecord& rec, int64_t trial_id);
    // One repeat failed max_retries + 1 times: pause instead of ending the session.
    void repeated_failures(const TrialLabel& label, int attempts, const std::string& last_reason);
    // The robot needs a person (it cannot walk: fallen or stuck; the arena keeper's rescue):
    // a pause of condition `fallen`. carry (the sim world's experimenter) is done at once and
    // the session resumes; without one it waits for the operator (or auto_retry_s). False: stop.
    bool person_needed(const std::string& reason, const std::function<void()>& carry);
    bool stopping() const { return stop_.load(); }
    // Lock-free (a SIGINT handler): ends a pause wait and makes before_trial return false.
    void request_stop() { stop_.store(true); }
    // The run ended: state complete, stopped or failed; the servos are released.
    void finished(const std::string& state, const std::string& message);

    const SessionStatus& status() const { return status_; }

private:
    struct Pause {
        Condition condition = Condition::none;
        std::string reason;
        std::string detail_json = "{}";  // figures of what caused it
    };
    bool check_rig(Pause& out);
    bool frames_ok(std::string& why, Condition& c);
    bool wait_paused(const Pause& p, const std::function<void()>& carry = {});
    bool cleared(Condition c, std::string& how, double& backoff_s);
    double first_check_s(Condition c) const;
    int64_t journal(const std::string& kind, const std::string& reason, const std::string& detail_json,
                    int64_t trial_id = 0);
    void publish();
    void set_state(const std::string& state);
    void say(const std::string& line);

    config::SessionConfig cfg_;
    Journal& journal_;
    vision::PoseStream& poses_;
    SupervisorParts parts_;
    FaultPolicy policy_;
    BatteryMonitor battery_;
    SessionStatus status_;
    std::optional<Pause> pending_;
    Verdict last_verdict_;
    TrialLabel last_label_;
    long resets_seen_ = -1;  // the board's resets as last seen (-1: not yet)
    std::atomic<bool> stop_{false};
};

}  // namespace gl::trainer
