#include <doctest/doctest.h>
#include <unistd.h>
#include <filesystem>
#include <map>
#include <set>
#include "config/session_file.h"
#include "trainer/csv_export.h"
#include "trainer/journal.h"
#include "trainer/session_dir.h"
#include "trainer/session_runner.h"
#include "trainer/analytic_robot.h"

using namespace gl::trainer;
namespace fs = std::filesystem;

namespace {

// A fresh scratch directory per test.
std::string scratch(const std::string& name) {
    fs::path p = fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / (name + "-" + std::to_string(getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

const char* kSmallSession = R"(
name = "small"
[ga]
generations = 3
initial_gaits = ["walk", "trot", "gallop"]
first_random = 2
random_per_generation = 1
mutation_per_generation = 2
pairing_per_generation = 2
archive_size = 3
seed = 5
[trial]
repeats = 2
)";

struct StopAfter : ProgressReporter {
    SessionRunner* runner = nullptr;
    int n = 0, count = 0;
    void trial_finished(const Progress&, bool, double, const std::string&) override {
        if (++count == n && runner) runner->request_stop();
    }
};

}  // namespace

TEST_CASE("session: full run journals every gait and trial, CSV has the documented header") {
    const std::string dir = scratch("full");
    Journal j = Journal::create(dir + "/journal.sqlite", kSmallSession, "small.toml");
    auto cfg = gl::config::load_session_text(j.session_text(), j.session_source());
    AnalyticRobotOptions opt;
    opt.fail_one_in = 3;
    AnalyticRobot robot(opt);
    ProgressReporter quiet;
    SessionRunner runner(cfg, robot, robot, j, quiet);
    SessionSummary s = runner.run();
    CHECK(s.complete);
    CHECK(s.gaits == 5 + 5 + 5);
    CHECK(s.valid_trials == 15 * 2);
    CHECK(s.attempts_this_run > 30);  // some first attempts failed and were retried
    CHECK(s.best_gait >= 1);
    CHECK(s.best_score > 0);

    auto gaits = j.gaits();
    REQUIRE(gaits.size() == 15);
    CHECK(gaits[0].op == Operator::named);
    CHECK(gaits[0].name == "walk");
    CHECK(gaits[3].op == Operator::random);
    CHECK(gaits[5].op == Operator::random);
    CHECK(gaits[6].op == Operator::mutation);
    CHECK(gaits[6].parents.size() == 1);
    CHECK(gaits[8].op == Operator::pairing);
    CHECK(gaits[8].parents.size() == 2);
    for (const auto& g : gaits)
        for (int p : g.parents) CHECK(p < g.gait);  // parents always come from earlier generations

    auto trials = j.trials();
    std::set<std::pair<int, int>> valid;
    int invalid = 0;
    for (const auto& t : trials) {
        if (t.valid) CHECK(valid.insert({t.label.gait, t.label.repeat}).second);  // never counted twice
        else {
            ++invalid;
            CHECK_FALSE(t.reason.empty());
        }
    }
    CHECK(valid.size() == 30);
    CHECK(invalid == static_cast<int>(trials.size()) - 30);
    CHECK(invalid > 0);
    // Directions alternate over attempts.
    for (std::size_t i = 0; i < trials.size(); ++i) CHECK(trials[i].label.direction == (i % 2 ? -1 : 1));
    // The track of a trial is journaled sample by sample.
    Track tr = j.track(trials.front().id);
    CHECK(tr.size() > 30);

    export_trials_csv(j, dir + "/trials.csv");
    std::string csv = gl::config::read_text_file(dir + "/trials.csv");
    CHECK(csv.rfind(std::string(kTrialsCsvHeader) + "\n", 0) == 0);
    CHECK(csv.rfind("generation,gait,operator,parents,T_ms,phi1,psi1,phi2,psi2,phi3,psi3,phi4,psi4,phib,psib,L_mm,"
                    "repeat,valid,reason,d_mm,v_mm_s,lpath_mm,w_mj,score\n",
                    0) == 0);
    CHECK(csv.find("\n1,1,named,,1200,0,0.7,0.25,0.7,0.5,0.7,0.75,0.7,0,0.25,35,") != std::string::npos);
    CHECK(csv.find("e-0") == std::string::npos);  // plain numbers
    std::size_t rows = 0;
    for (char c : csv) rows += c == '\n';
    CHECK(rows == trials.size() + 1);
}

TEST_CASE("session: stopping and resuming in-process gives the uninterrupted result") {
    const std::string ref_dir = scratch("ref"), dir = scratch("stopped");
    std::string ref_csv;
    {
        Journal j = Journal::create(ref_dir + "/journal.sqlite", kSmallSession, "small.toml");
        auto cfg = gl::config::load_session_text(j.session_text(), "s");
        AnalyticRobotOptions opt;
        opt.fail_one_in = 3;
        AnalyticRobot robot(opt);
        ProgressReporter quiet;
        SessionRunner(cfg, robot, robot, j, quiet).run();
        ref_csv = trials_csv(j);
    }
    {
        Journal j = Journal::create(dir + "/journal.sqlite", kSmallSession, "small.toml");
        auto cfg = gl::config::load_session_text(j.session_text(), "s");
        for (int stop_at : {1, 7, 4, 13}) {
            AnalyticRobotOptions opt;
            opt.fail_one_in = 3;
            AnalyticRobot robot(opt);
            StopAfter stopper;
            stopper.n = stop_at;
            SessionRunner runner(cfg, robot, robot, j, stopper);
            stopper.runner = &runner;
            CHECK_FALSE(runner.run().complete);
        }
    }
    Journal j = Journal::open(dir + "/journal.sqlite");
    auto cfg = gl::config::load_session_text(j.session_text(), "s");
    AnalyticRobotOptions opt;
    opt.fail_one_in = 3;
    AnalyticRobot robot(opt);
    ProgressReporter quiet;
    CHECK(SessionRunner(cfg, robot, robot, j, quiet).run().complete);
    CHECK(trials_csv(j) == ref_csv);
}

TEST_CASE("session: a passive-back session never moves the back genes") {
    const std::string dir = scratch("passive");
    std::string text = std::string(kSmallSession) + "[frozen]\nphib = 0\npsib = 0\n";
    Journal j = Journal::create(dir + "/journal.sqlite", text, "passive.toml");
    auto cfg = gl::config::load_session_text(j.session_text(), "s");
    AnalyticRobot robot;
    ProgressReporter quiet;
    SessionRunner(cfg, robot, robot, j, quiet).run();
    for (const auto& g : j.gaits()) {
        CHECK(g.genes.phase(4) == 0.0);
        CHECK(g.genes.duty(4) == 0.0);
    }
}

TEST_CASE("session: persistent measurement failure stalls the session instead of scoring it") {
    struct BrokenSensor : AnalyticRobot {
        TrialOutcome wait_trial_done(double t) override {
            TrialOutcome o = AnalyticRobot::wait_trial_done(t);
            o.energy_mj = 0;  // INA219 missing
            return o;
        }
    };
    const std::string dir = scratch("stall");
    Journal j = Journal::create(dir + "/journal.sqlite", kSmallSession, "small.toml");
    auto cfg = gl::config::load_session_text(j.session_text(), "s");
    BrokenSensor robot;
    ProgressReporter quiet;
    SessionRunner runner(cfg, robot, robot, j, quiet);
    CHECK_THROWS_WITH_AS(runner.run(), doctest::Contains("energy sensor"), SessionStalled);
    auto trials = j.trials();
    CHECK(trials.size() == static_cast<std::size_t>(cfg.trial.max_retries + 1));
    for (const auto& t : trials) CHECK_FALSE(t.valid);
}

TEST_CASE("journal: refuses to overwrite, refuses foreign files") {
    const std::string dir = scratch("journal");
    { Journal::create(dir + "/j.sqlite", kSmallSession, "s"); }
    CHECK_THROWS_AS(Journal::create(dir + "/j.sqlite", kSmallSession, "s"), JournalError);
    CHECK_THROWS_WITH(Journal::open(dir + "/missing.sqlite"), doctest::Contains("no journal"));
    {
        std::FILE* f = std::fopen((dir + "/junk.sqlite").c_str(), "w");
        std::fputs("hello", f);
        std::fclose(f);
    }
    CHECK_THROWS_AS(Journal::open(dir + "/junk.sqlite"), JournalError);
    Journal j = Journal::open(dir + "/j.sqlite");
    CHECK(j.session_text() == kSmallSession);
    CHECK(j.planned_generations() == 0);
    CHECK(split_parents("3;17") == std::vector<int>{3, 17});
    CHECK(join_parents({3, 17}) == "3;17");
    CHECK(split_parents("").empty());
}

TEST_CASE("progress: plain log lines when not a terminal") {
    std::FILE* f = std::tmpfile();
    {
        ConsoleProgress p(f);  // a file is not a terminal
        Progress pr{2, 15, 14, 4, 10, 1, 3, 1, 30, 450, true, 1.25, 7};
        p.trial_started(pr);
        p.trial_finished(pr, false, 0, "tracking lost");
        pr.trials_done = 31;
        p.trial_finished(pr, true, 1.5, "");
    }
    std::rewind(f);
    char buf[1024] = {};
    std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    std::string out(buf, n);
    CHECK(out.find('\r') == std::string::npos);
    CHECK(out.find("gen 2/15  gait 14 (4/10)  repeat 1/3") != std::string::npos);
    CHECK(out.find("INVALID: tracking lost") != std::string::npos);
    CHECK(out.find("best 1.25 (gait 7)") != std::string::npos);
    CHECK(out.find("score 1.5") != std::string::npos);
    CHECK(ConsoleProgress::format_duration(3725) == "1h02m");
    CHECK(ConsoleProgress::format_duration(185) == "3m05s");
}

TEST_CASE("session directory: create, refuse to recreate, resume with the journaled settings") {
    const std::string dir = scratch("sessiondir") + "/s1";
    const std::string file = scratch("sessiondir-file") + "/small.toml";
    {
        std::FILE* f = std::fopen(file.c_str(), "w");
        std::fputs(kSmallSession, f);
        std::fclose(f);
    }
    {
        SessionDir s = create_session_dir(dir, file);
        CHECK(s.config.ga.generations == 3);
        CHECK(fs::exists(journal_path(dir)));
    }
    CHECK_THROWS_AS(create_session_dir(dir, file), JournalError);
    {
        std::FILE* f = std::fopen(file.c_str(), "w");
        std::fputs("[ga]\ngenerations = 9\n", f);
        std::fclose(f);
    }
    SessionDir r = resume_session_dir(dir);
    CHECK(r.config.ga.generations == 3);  // the journal's copy, not the edited file
    CHECK_THROWS_WITH(resume_session_dir(dir + "-nope"), doctest::Contains("no journal"));
    {
        std::FILE* f = std::fopen(file.c_str(), "w");
        std::fputs("[ga]\nrho = 7\n", f);
        std::fclose(f);
    }
    CHECK_THROWS_WITH(create_session_dir(dir + "-bad", file), doctest::Contains("ga.rho"));
    CHECK_FALSE(fs::exists(dir + "-bad"));
}
