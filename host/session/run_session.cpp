#include "session/run_session.h"
#include <filesystem>
#include "report/analysis.h"
#include "report/report.h"
#include "trainer/csv_export.h"

namespace gl::session {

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
    runner.set_hooks(options.hooks);
    if (options.on_runner) options.on_runner(&runner);
    try {
        res.summary = runner.run();
    } catch (...) {
        if (options.on_runner) options.on_runner(nullptr);
        trainer::export_trials_csv(sd.journal, res.csv_path);
        throw;
    }
    if (options.on_runner) options.on_runner(nullptr);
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
