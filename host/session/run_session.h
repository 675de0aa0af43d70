// Running one session directory to its end, as `gaitlab train` does after it has created or
// reopened DIR, and `gaitlab experiment` for each of its sub-sessions: the SessionRunner over
// the given robot and pose stream, DIR/trials.csv exported at the end (also when the run
// throws), DIR/report.html written unless disabled. Also the state of a session directory and
// the rebuild of its outputs (`gaitlab report DIR`). The robot and pose stream are interfaces,
// so tests drive it with trainer::AnalyticRobot.
#pragma once
#include <functional>
#include <string>
#include "trainer/progress.h"
#include "trainer/rig_probe.h"
#include "trainer/session_clock.h"
#include "trainer/session_dir.h"
#include "trainer/assistance.h"
#include "trainer/session_runner.h"

namespace gl::session {

enum class SessionState { absent, incomplete, complete };
// From DIR/journal.sqlite alone: absent (no journal), complete (every configured generation
// planned and every gait scored), else incomplete.
SessionState session_state(const std::string& dir);
const char* to_string(SessionState s);

struct SessionRunOptions {
    bool write_report = true;
    // Called with the runner before it starts and with nullptr after it returned or threw
    // (e.g. to let a SIGINT handler call request_stop()).
    std::function<void(trainer::SessionRunner*)> on_runner;
    // Fault handling (trainer/fault_supervisor.h): with a clock, faults pause the session instead
    // of ending it; DIR/status.json is kept, DIR/control is obeyed (session/control_file.h), the
    // session file's [notify] command is run, and session_start / session_end are journaled.
    trainer::Clock* clock = nullptr;
    trainer::RigProbe* probe = nullptr;  // the rig's checks and servo release (null: none)
    std::string setup_json = "{}";       // the session_start event's detail (rig/rig_setup.h)
    // Called with each fault, pause and resume as journaled (e.g. the sim world's operator
    // swapping the battery when a battery pause is announced).
    std::function<void(const trainer::JournalEvent&)> on_event;
    // Called around every trial (the arena keeper: interventions, homing, planning, the
    // boundary guard); null: none.
    trainer::TrialHooks* hooks = nullptr;
    // A rescue the arena keeper asks for pauses the session (trainer::PausingAssistance): set
    // to the supervisor's person_needed for the run, cleared after it.
    trainer::PausingAssistance* rescue = nullptr;
};

struct SessionRunResult {
    trainer::SessionSummary summary;
    std::string csv_path;
    std::string report_path;  // empty when not written
};

// Without a clock in the options, throws what SessionRunner::run throws (SessionStalled, JournalError, robot errors) after the
// CSV export; report errors (e.g. GnuplotMissing) propagate after the session itself is done.
SessionRunResult run_session(trainer::SessionDir& sd, trainer::TrialRobot& robot, vision::PoseStream& poses,
                             trainer::ProgressReporter& progress, const SessionRunOptions& options = {});

// Rebuilds DIR/trials.csv and DIR/report.html from DIR/journal.sqlite (`gaitlab report DIR`).
// Returns the report path; the CSV is written first, so it exists even without gnuplot.
std::string rebuild_outputs(const std::string& dir);

}  // namespace gl::session
