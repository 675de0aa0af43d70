// run_session() over the analytic robot model: a session directory run in two goes (stopped,
// then resumed) to its end, its state from the journal, and its outputs rebuilt.
#include <doctest/doctest.h>
#include "report_test_util.h"
#include "session/run_session.h"
#include "trainer/session_dir.h"

using namespace gl::session;

TEST_CASE("run_session runs a session dir to its end, state goes absent -> incomplete -> complete") {
    const std::string dir = rt::scratch("run-session") + "/active-seed1";
    CHECK(session_state(dir) == SessionState::absent);
    gl::trainer::AnalyticRobot robot;
    {
        auto sd = gl::trainer::create_session_dir_from_text(dir, rt::small_session(2, 1), "test.toml");
        rt::StopAfter stop;
        stop.n = 4;
        SessionRunOptions opt;
        opt.on_runner = [&](gl::trainer::SessionRunner* r) { stop.runner = r; };
        auto res = run_session(sd, robot, robot, stop, opt);
        CHECK(!res.summary.complete);
        CHECK(stop.runner == nullptr);
        CHECK(rt::fs::exists(res.csv_path));
        CHECK(res.report_path == dir + "/report.html");
    }
    CHECK(session_state(dir) == SessionState::incomplete);
    {
        auto sd = gl::trainer::resume_session_dir(dir);
        gl::trainer::ProgressReporter quiet;
        auto res = run_session(sd, robot, robot, quiet);
        CHECK(res.summary.complete);
        CHECK(res.summary.valid_trials == 10 * 2);
    }
    CHECK(session_state(dir) == SessionState::complete);
    // `gaitlab report DIR`: CSV and report rebuilt from the journal.
    rt::fs::remove(dir + "/trials.csv");
    rt::fs::remove(dir + "/report.html");
    CHECK(rebuild_outputs(dir) == dir + "/report.html");
    CHECK(rt::fs::exists(dir + "/trials.csv"));
    CHECK(rt::count(rt::read(dir + "/trials.csv"), "\n") == 1 + 20);
    CHECK_THROWS(rebuild_outputs(dir + "-missing"));
}
