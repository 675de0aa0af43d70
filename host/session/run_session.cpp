#include "session/run_session.h"
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include "report/analysis.h"
#include "report/report.h"
#include "session/control_file.h"
#include "session/notifier.h"
#include "session/status_file.h"
#include "trainer/csv_export.h"
#include "trainer/fault_supervisor.h"

namespace gl::session {

namespace {
// Hands each status and event to every observer, and each event to a callback.
struct FanOut final : trainer::SessionObserver {
    std::vector<trainer::SessionObserver*> to;
    std::function<void(const trainer::JournalEvent&)> on_event;
    void status_changed(const trainer::SessionStatus& s) override {
        for (auto* o : to) o->status_changed(s);
    }
    void event(const trainer::JournalEvent& e) override {
        for (auto* o : to) o->event(e);
        if (on_event) on_event(e);
    }
};
}  // namespace

SessionState session_state(const std::string& dir) {
    const std::string jp = trainer::journal_path(dir);
    if (!std::filesystem::exists(jp)) return SessionState::absent;
    trainer::Journal j = trainer::Journal::open(jp);
    return report::analyse_session(j).complete ? SessionState::complete : SessionState::incomplete;
}

const char* to_string(SessionState s) {
    switch (s) {
    case SessionState::absent: return "absent";
    case SessionState::incomplete: return "incomplete";
    case SessionState::complete: return "complete";
    }
    return "?";
}

SessionRunResult run_session(trainer::SessionDir& sd, trainer::TrialRobot& robot, vision::PoseStream& poses,
                             trainer::ProgressReporter& progress, const SessionRunOptions& options) {
    SessionRunResult res;
    res.csv_path = trainer::trials_csv_path(sd.dir);
    trainer::SessionRunner runner(sd.config, robot, poses, sd.journal, progress);
    // Fault handling: the supervisor and the operator's outputs around it.
    std::optional<ControlFile> control;
    std::optional<StatusFile> status;
    std::optional<Notifier> notifier;
    FanOut observers;
    std::optional<trainer::FaultSupervisor> supervisor;
    if (options.clock) {
        control.emplace(sd.dir);
        control->discard_stale();
        status.emplace(sd.dir);
        notifier.emplace(sd.config.notify, sd.dir, &sd.journal,
                         [&progress](const std::string& l) { progress.message(l); });
        observers.to = {&*status, &*notifier};
        observers.on_event = options.on_event;
        trainer::SupervisorParts parts;
        parts.clock = options.clock;
        parts.probe = options.probe;
        parts.control = &*control;
        parts.observer = &observers;
        parts.progress = &progress;
        supervisor.emplace(sd.config, sd.journal, poses, parts);
        runner.set_supervisor(&*supervisor);
        if (options.rescue)
            options.rescue->set_pause([&supervisor](const std::string& reason, const std::function<void()>& carry) {
                return supervisor->person_needed(reason, carry);
            });
        sd.journal.commit_event({0, options.clock->wall_time(), "session_start",
                                 sd.journal.trials().empty() ? "new session" : "resumed", options.setup_json, 0});
    }
    auto end = [&](const std::string& state, const std::string& why) {
        if (options.rescue) options.rescue->set_pause({});
        if (!supervisor) return;
        supervisor->finished(state, why);
        nlohmann::json d{{"state", state},
                         {"attempts", supervisor->status().attempts},
                         {"pauses", supervisor->status().pauses},
                         {"faults", supervisor->status().faults}};
        sd.journal.commit_event({0, options.clock->wall_time(), "session_end", why, d.dump(), 0});
    };
    runner.set_hooks(options.hooks);
    if (options.on_runner) options.on_runner(&runner);
    try {
        res.summary = runner.run();
    } catch (const std::exception& e) {
        if (options.on_runner) options.on_runner(nullptr);
        end("failed", e.what());
        trainer::export_trials_csv(sd.journal, res.csv_path);
        throw;
    } catch (...) {
        if (options.on_runner) options.on_runner(nullptr);
        end("failed", "unknown error");
        trainer::export_trials_csv(sd.journal, res.csv_path);
        throw;
    }
    if (options.on_runner) options.on_runner(nullptr);
    end(res.summary.complete ? "complete" : "stopped",
        res.summary.complete ? "every generation done" : "stopped by the operator");
    trainer::export_trials_csv(sd.journal, res.csv_path);
    if (options.write_report) res.report_path = report::write_report(sd.journal, sd.dir);
    return res;
}

std::string rebuild_outputs(const std::string& dir) {
    const std::string jp = trainer::journal_path(dir);
    if (!std::filesystem::exists(jp)) throw std::runtime_error(dir + ": no session journal (" + jp + ")");
    trainer::Journal j = trainer::Journal::open(jp);
    trainer::export_trials_csv(j, trainer::trials_csv_path(dir));
    return report::write_report(j, dir);
}

}  // namespace gl::session
