#include <doctest/doctest.h>
#include <cmath>
#include "report/comparison.h"
#include "report/robustness.h"
#include "report_test_util.h"
#include "trainer/session_dir.h"

using namespace gl::report;
using gl::trainer::Journal;

namespace {
bool close(double a, double b) { return std::fabs(a - b) <= 1e-5 * std::max(std::fabs(a), std::fabs(b)) + 1e-12; }

struct AnalyticTrialRig : TrialRig {
    gl::trainer::AnalyticRobot model;
    gl::trainer::TrialRobot& robot() override { return model; }
    gl::vision::PoseStream& poses() override { return model; }
};
}  // namespace

TEST_CASE("experiment: comparison of active and passive arms over seeds matches the sub-sessions") {
    const std::string out = rt::scratch("compare");
    std::vector<ArmSession> sessions;
    for (unsigned seed : {1u, 2u}) {
        for (bool passive : {false, true}) {
            ArmSession s{passive ? "passive" : "active", seed,
                         out + "/" + (passive ? "passive" : "active") + "-seed" + std::to_string(seed)};
            rt::fs::create_directories(s.dir);
            // passive seed 2 is cut short after generation 1 (a partial sub-session)
            rt::run_analytic_session(s.dir, rt::small_session(3, seed, passive), 0, passive && seed == 2 ? 10 : 0);
            sessions.push_back(s);
        }
    }
    sessions.push_back({"active", 3, out + "/active-seed3"});  // not started

    auto st = compare_arms(sessions);
    REQUIRE(st.size() == 2);
    CHECK(st[0].arm == "active");
    CHECK(st[1].arm == "passive");
    REQUIRE(st[0].generations.size() == 3);
    REQUIRE(st[1].generations.size() == 3);
    for (std::size_t arm = 0; arm < 2; ++arm) {
        std::vector<std::map<int, rt::GenTruth>> truths;
        for (const auto& s : sessions)
            if (s.arm == st[arm].arm && rt::fs::exists(s.dir + "/journal.sqlite"))
                truths.push_back(rt::truth(Journal::open(s.dir + "/journal.sqlite"), 2));
        for (const auto& g : st[arm].generations) {
            std::vector<double> v;
            for (auto& t : truths)
                if (t.contains(g.generation) && t.at(g.generation).so_far > 0) v.push_back(t.at(g.generation).so_far);
            REQUIRE(g.n == static_cast<int>(v.size()));
            double mean = 0, mn = v[0], mx = v[0];
            for (double x : v) mean += x, mn = std::min(mn, x), mx = std::max(mx, x);
            mean /= v.size();
            CHECK(close(g.mean, mean));
            CHECK(close(g.min, mn));
            CHECK(close(g.max, mx));
        }
    }
    CHECK(st[1].generations[0].n == 2);
    CHECK(st[1].generations[2].n == 1);  // only passive seed 1 reached generation 3

    const std::string path = write_comparison(sessions, out);
    CHECK(path == out + "/comparison.html");
    const std::string html = rt::read(path);
    CHECK(rt::count(html, "<svg") == 2);
    CHECK(html.find("<script") == std::string::npos);
    auto rows = rt::table_rows(html, "stats-active");
    REQUIRE(rows.size() == 3);
    CHECK(close(std::stod(rows[2][2]), st[0].generations[2].mean));
    auto fin = rt::table_rows(html, "final-best");
    REQUIRE(fin.size() == 5);
    CHECK(fin[4][2] == "not started");
    CHECK(fin[3][2].find("partial") == 0);
    CHECK(fin[0][2].find("complete") == 0);
    CHECK(fin[0][2].find("href=\"active-seed1/report.html\"") != std::string::npos);
    // Passive sessions keep the back still: their best gaits have phib = psib = 0.
    CHECK(fin[1][15] == "0");
    CHECK(fin[1][16] == "0");
}

TEST_CASE("experiment: payload robustness re-scores a gait per payload with retries") {
    auto cfg = gl::config::load_session_text(rt::small_session(1, 1), "test.toml");
    std::vector<double> payloads_seen;
    RigFactory make = [&](double p) {
        payloads_seen.push_back(p);
        return std::make_unique<AnalyticTrialRig>();
    };
    std::vector<RobustnessGait> gaits{{"trot", gl::trainer::named_gait("trot")},
                                      {"walk", gl::trainer::named_gait("walk")}};
    auto res = run_robustness(gaits, {0, 50, 100}, 3, cfg, make);
    CHECK(payloads_seen == std::vector<double>{0, 50, 100});  // one rig per payload
    REQUIRE(res.rows.size() == 6);
    CHECK(res.rows[0].gait == "trot");
    CHECK(res.rows[0].payload_g == 0);
    CHECK(res.rows[2].payload_g == 100);
    CHECK(res.rows[3].gait == "walk");
    CHECK(res.trials.size() == 18);
    for (const auto& r : res.rows) {
        CHECK(r.valid == 3);
        CHECK(r.score > 0);
        CHECK(r.v_mm_s > 0);
        CHECK(r.w_mj > 0);
    }
    double sum = 0;
    for (const auto& t : res.trials)
        if (t.gait == "walk" && t.payload_g == 50) sum += t.score;
    CHECK(close(res.rows[4].score, sum / 3));
    const std::string csv = robustness_csv(res);
    CHECK(csv.rfind("gait,payload_g,repeat,attempt,valid,reason,d_mm,v_mm_s,w_mj,score\n", 0) == 0);
    CHECK(rt::count(csv, "\n") == 19);
    CHECK(robustness_text(res).find("walk") != std::string::npos);
    CHECK(rt::table_rows(robustness_html(res), "robustness").size() == 6);

    // The comparison page carries the table.
    const std::string out = rt::scratch("robust");
    const std::string html = rt::read(write_comparison({}, out, &res));
    CHECK(rt::table_rows(html, "robustness").size() == 6);
}
