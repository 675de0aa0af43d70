#include <doctest/doctest.h>
#include <cmath>
#include "report/analysis.h"
#include "report/arena_events.h"
#include "report/gnuplot.h"
#include "report/report.h"
#include "report_test_util.h"

using namespace gl::report;
using gl::trainer::Journal;

namespace {
bool close(double a, double b) { return std::fabs(a - b) <= 1e-5 * std::max(std::fabs(a), std::fabs(b)) + 1e-12; }

// Every plot is one inline SVG; the page needs nothing from outside.
void check_self_contained(const std::string& html, int plots) {
    CHECK(rt::count(html, "<svg") == plots);
    CHECK(rt::count(html, "</svg>") == plots);
    CHECK(rt::count(html, "<figure class=\"plot\"") == plots);
    CHECK(html.find("<script") == std::string::npos);
    CHECK(html.find("<?xml") == std::string::npos);
    CHECK(html.find(" src=") == std::string::npos);
    CHECK(html.find("<link") == std::string::npos);
}
}  // namespace

TEST_CASE("report: trajectory generations follow the paper's Fig. 6 and shrink for short sessions") {
    CHECK(trajectory_generations(0).empty());
    CHECK(trajectory_generations(1) == std::vector<int>{1});
    CHECK(trajectory_generations(3) == std::vector<int>{1, 2, 3});
    CHECK(trajectory_generations(5) == std::vector<int>{1, 3, 4, 5});
    CHECK(trajectory_generations(12) == std::vector<int>{1, 4, 10, 12});
    CHECK(trajectory_generations(15) == std::vector<int>{1, 4, 10, 15});
    CHECK(trajectory_generations(20) == std::vector<int>{1, 4, 10, 20});
}

TEST_CASE("report: inline SVG loses its prolog and gets prefixed ids") {
    std::string svg =
        "<?xml version=\"1.0\"?>\n<svg viewBox='0 0 1 1'>\n<g id=\"gnuplot_canvas\"><path id='gpPt0'/>"
        "<use xlink:href='#gpPt0'/><rect fill='url(#grad)'/></g></svg>";
    std::string s = inline_svg(svg, "p1");
    CHECK(s.rfind("<svg", 0) == 0);
    CHECK(s.find("id=\"p1-gnuplot_canvas\"") != std::string::npos);
    CHECK(s.find("id='p1-gpPt0'") != std::string::npos);
    CHECK(s.find("href='#p1-gpPt0'") != std::string::npos);
    CHECK(s.find("url(#p1-grad)") != std::string::npos);
}

TEST_CASE("report: a 3-generation session on the analytic robot: numbers match the journal, one SVG per plot") {
    const std::string dir = rt::scratch("full");
    auto sum = rt::run_analytic_session(dir, rt::small_session(3, 5), /*fail_one_in=*/3);
    REQUIRE(sum.complete);
    Journal j = Journal::open(dir + "/journal.sqlite");
    const auto t = rt::truth(j, 2);

    SessionAnalysis a = analyse_session(j);
    CHECK(a.complete);
    REQUIRE(a.generations.size() == 3);
    CHECK(a.invalid_trials > 0);
    CHECK(a.valid_trials == 30);
    CHECK(a.attempts == a.valid_trials + a.invalid_trials);
    for (const auto& g : a.generations) {
        const auto& gt = t.at(g.generation);
        REQUIRE(g.best_gait);
        CHECK(*g.best_gait == gt.best_gait);
        CHECK(close(g.best, gt.best));
        CHECK(close(g.mean, gt.mean));
        CHECK(close(g.best_so_far, gt.so_far));
    }
    REQUIRE(a.best_gait);
    CHECK(*a.best_gait == sum.best_gait);
    CHECK(close(a.find_gait(*a.best_gait)->score, sum.best_score));
    REQUIRE(!a.best_vs_trials.empty());
    CHECK(close(a.best_vs_trials.back().best, sum.best_score));

    const std::string path = write_report(j, dir);
    CHECK(path == dir + "/report.html");
    REQUIRE(rt::fs::exists(path));
    const std::string html = rt::read(path);
    check_self_contained(html, 3);
    CHECK(html.find("Session complete") != std::string::npos);
    CHECK(html.find("name = &quot;active-small&quot;") != std::string::npos);  // the session text
    for (const char* f :
         {"score.gp", "score.dat", "trajectories.gp", "track-gen1.dat", "track-gen3.dat", "best-vs-trials.dat"})
        CHECK(rt::fs::exists(dir + "/report-data/" + f));

    // The per-generation table holds the independently computed figures.
    auto rows = rt::table_rows(html, "generations");
    REQUIRE(rows.size() == 3);
    for (const auto& r : rows) {
        REQUIRE(r.size() == 8);
        const auto& gt = t.at(std::stoi(r[0]));
        CHECK(std::stoi(r[3]) == gt.best_gait);
        CHECK(close(std::stod(r[4]), gt.best));
        CHECK(close(std::stod(r[5]), gt.mean));
        CHECK(close(std::stod(r[7]), gt.so_far));
    }
    // The best-gaits table is sorted by score and starts with the session's best gait.
    auto best = rt::table_rows(html, "best-gaits");
    REQUIRE(best.size() == 10);
    CHECK(std::stoi(best[0][1]) == sum.best_gait);
    CHECK(close(std::stod(best[0][17]), sum.best_score));
    for (std::size_t i = 1; i < best.size(); ++i) CHECK(std::stod(best[i][17]) <= std::stod(best[i - 1][17]));
    // One trajectory panel per generation (3 generations), each the generation's best gait.
    auto traj = rt::table_rows(html, "trajectories");
    REQUIRE(traj.size() == 3);
    for (const auto& r : traj) {
        CHECK(std::stoi(r[1]) == t.at(std::stoi(r[0])).best_gait);
        CHECK(r[4] == "2");
    }
    // Invalid attempts by reason add up.
    int inv = 0;
    for (const auto& r : rt::table_rows(html, "invalid")) inv += std::stoi(r[1]);
    CHECK(inv == a.invalid_trials);
}

TEST_CASE("report: partial sessions (1 generation, stopped early, nothing scored, all invalid)") {
    SUBCASE("one generation stopped part-way") {
        const std::string dir = rt::scratch("partial");
        auto sum = rt::run_analytic_session(dir, rt::small_session(3, 7), 0, /*stop_after=*/5);
        CHECK(!sum.complete);
        Journal j = Journal::open(dir + "/journal.sqlite");
        SessionAnalysis a = analyse_session(j);
        CHECK(!a.complete);
        REQUIRE(a.generations.size() == 1);
        CHECK(a.generations[0].scored == 2);  // 5 trials of 2 repeats each
        const std::string html = rt::read(write_report(j, dir));
        check_self_contained(html, 3);
        CHECK(html.find("Partial session") != std::string::npos);
        CHECK(rt::table_rows(html, "generations").size() == 1);
        CHECK(rt::table_rows(html, "best-gaits").size() == 2);
    }
    SUBCASE("planned but no trial at all") {
        const std::string dir = rt::scratch("empty");
        {
            Journal j = Journal::create(dir + "/journal.sqlite", rt::small_session(2, 3), "test.toml");
            auto cfg = gl::config::load_session_text(j.session_text(), "test.toml");
            gl::trainer::AnalyticRobot robot;
            gl::trainer::ProgressReporter quiet;
            gl::trainer::SessionRunner r(cfg, robot, robot, j, quiet);
            r.request_stop();  // plans generation 1, then stops before its first trial
            CHECK(!r.run().complete);
        }
        Journal j = Journal::open(dir + "/journal.sqlite");
        const std::string html = rt::read(write_report(j, dir));
        check_self_contained(html, 3);
        CHECK(html.find("No gait scored yet") != std::string::npos);
        CHECK(rt::table_rows(html, "best-gaits").empty());
        auto rows = rt::table_rows(html, "generations");
        REQUIRE(rows.size() == 1);
        CHECK(rows[0][2] == "0");
        CHECK(rows[0][4] == "?");
    }
    SUBCASE("journal with no generation planned") {
        const std::string dir = rt::scratch("fresh");
        Journal j = Journal::create(dir + "/journal.sqlite", rt::small_session(2, 3), "test.toml");
        const std::string html = rt::read(write_report(j, dir));
        check_self_contained(html, 3);
        CHECK(rt::table_rows(html, "generations").empty());
    }
    SUBCASE("every attempt invalid") {
        struct Broken : gl::trainer::AnalyticRobot {
            void start_trial(int, int) override { throw gl::trainer::TrialFailure("serial link lost: board silent"); }
        };
        const std::string dir = rt::scratch("broken");
        {
            Journal j = Journal::create(dir + "/journal.sqlite", rt::small_session(2, 3), "test.toml");
            auto cfg = gl::config::load_session_text(j.session_text(), "test.toml");
            Broken robot;
            gl::trainer::ProgressReporter quiet;
            gl::trainer::SessionRunner r(cfg, robot, robot, j, quiet);
            CHECK_THROWS_AS(r.run(), gl::trainer::SessionStalled);
        }
        Journal j = Journal::open(dir + "/journal.sqlite");
        SessionAnalysis a = analyse_session(j);
        CHECK(a.valid_trials == 0);
        CHECK(a.invalid_trials == 4);  // 1 + max_retries (3)
        const std::string html = rt::read(write_report(j, dir));
        check_self_contained(html, 3);
        auto inv = rt::table_rows(html, "invalid");
        REQUIRE(inv.size() == 1);
        CHECK(inv[0][0] == "serial link lost");
        CHECK(inv[0][1] == "4");
        CHECK(inv[0][2] == "serial link lost: board silent");
    }
}

TEST_CASE("report: without gnuplot the error names it and the Debian package") {
    const std::string dir = rt::scratch("nognuplot");
    rt::run_analytic_session(dir, rt::small_session(1, 3));
    Journal j = Journal::open(dir + "/journal.sqlite");
    const std::string empty_bin = dir + "/empty-bin";
    rt::fs::create_directories(empty_bin);
    rt::ScopedEnv path("PATH", empty_bin.c_str());
    rt::ScopedEnv gp("GAITLAB_GNUPLOT", nullptr);
    std::string what;
    try {
        write_report(j, dir);
    } catch (const GnuplotMissing& e) {
        what = e.what();
    }
    CHECK(what.find("gnuplot") != std::string::npos);
    CHECK(what.find("gnuplot-nox") != std::string::npos);
    CHECK(!rt::fs::exists(dir + "/report.html"));
    {
        rt::ScopedEnv bad("GAITLAB_GNUPLOT", (empty_bin + "/nope").c_str());
        CHECK_THROWS_AS(write_report(j, dir), GnuplotMissing);
    }
}

TEST_CASE("report: interventions, homing walks and boundary ends from the journal's events") {
    const std::string dir = rt::scratch("arena-events");
    auto sum = rt::run_analytic_session(dir, rt::small_session(1, 5), 0);
    REQUIRE(sum.complete);
    Journal j = Journal::open(dir + "/journal.sqlite");
    j.commit_event({0, "", "intervention", "rescue: homing failed: stuck", R"({"to":[300,200,0]})", 4});
    j.commit_event({0, "", "homing", "homing: reached",
                    R"({"walk":"homing","success":true,"time_s":3.5,"energy_mj":24000,"distance_mm":130,"legs":2})",
                    0});
    j.commit_event({0, "", "homing", "homing: failed: stuck",
                    R"({"walk":"homing","success":false,"time_s":1.5,"energy_mj":6000,"distance_mm":4,"legs":2})", 0});
    j.commit_event({0, "", "boundary", "trial stopped", "{}", 5});
    const ArenaEventCounts c = count_arena_events(j);
    CHECK(c.interventions == 1);
    CHECK(c.homing_walks == 2);
    CHECK(c.homing_failures == 1);
    CHECK(c.homing_s == doctest::Approx(5.0));
    CHECK(c.homing_mj == doctest::Approx(30000));
    CHECK(c.homing_mm == doctest::Approx(134));
    CHECK(c.boundary_ends == 1);
    const std::string html = rt::read(write_report(j, dir));
    CHECK(html.find("Human interventions: <strong>1</strong>") != std::string::npos);
    CHECK(html.find("rescue: homing failed: stuck") != std::string::npos);
    CHECK(html.find("Homing walks (never scored): 2, 1 failed; 5 s, 30 J") != std::string::npos);
}
