// What a running session is doing and why it waits, for the status file (session/status_file.h,
// DIR/status.json) and the notification command: kept by the FaultSupervisor and handed to a
// SessionObserver whenever it changes.
#pragma once
#include <map>
#include <string>
#include "trainer/journal.h"

namespace gl::trainer {

struct SessionStatus {
    // starting, running (a trial or the checks before it), paused, stopped (by the operator or
    // SIGINT; resumable), complete, failed (an error ended the process).
    std::string state = "starting";
    std::string since;  // wall time the state was entered
    std::string updated;
    // The trial running or about to run (0 when none yet).
    int generation = 0, generations = 0, gait = 0, repeat = 0, repeats = 0, attempt = 0, direction = 0;
    int trials_done = 0, trials_total = 0;  // scored repeats in the whole session
    // While paused.
    std::string pause_condition;  // fault_policy.h to_string(Condition)
    std::string pause_reason;     // one line
    std::string pause_clears;     // what ends the pause by itself, for people
    std::string next_check;       // wall time of the next automatic check ("" = operator only)
    // Counters of this run.
    int attempts = 0, valid = 0, invalid = 0, pauses = 0, resumes = 0;
    std::map<std::string, int> faults;  // by kind
    std::string last_fault, last_fault_time;
    std::string message;  // how it ended (stopped/complete/failed)
};

class SessionObserver {
public:
    virtual ~SessionObserver() = default;
    virtual void status_changed(const SessionStatus&) {}
    // A pause, resume or fault as journaled (kind, reason, detail JSON, wall time, trial id).
    virtual void event(const JournalEvent&) {}
};

}  // namespace gl::trainer
