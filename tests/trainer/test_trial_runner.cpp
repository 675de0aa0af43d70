#include <doctest/doctest.h>
#include <cmath>
#include <functional>
#include <string>
#include <vector>
#include "trainer/trial_runner.h"

using namespace gl::trainer;

namespace {

// A scripted robot: records the calls, returns a configurable outcome.
struct ScriptedRobot : TrialRobot {
    std::vector<std::string> calls;
    TrialOutcome outcome{"", 1234.0, 200.0, 5.53, "cycles_done", "tel"};
    bool throw_link_lost = false;
    int cycles = 0, direction = 0;
    void hold_start_pose(double) override { calls.push_back("hold"); }
    void set_gait(const Genes&) override { calls.push_back("set_gait"); }
    void start_trial(int c, int d) override {
        calls.push_back("start");
        cycles = c;
        direction = d;
    }
    TrialOutcome wait_trial_done(double) override {
        calls.push_back("done");
        if (throw_link_lost) throw TrialFailure("link lost: no reply for 1 s");
        return outcome;
    }
    void stop() noexcept override { calls.push_back("stop"); }
};

// A pose stream generated from a position function, 30 fps, until `end_s` (then it ends).
struct GeneratedStream : gl::vision::PoseStream {
    std::function<std::pair<double, double>(double)> pos;
    std::function<bool(double)> valid = [](double) { return true; };
    double end_s = 100, t = 0;
    int flushes = 0;
    bool next(gl::vision::PoseSample& out, double) override {
        if (t > end_s) return false;
        auto [x, y] = pos(t);
        out = {50.0 + t, x, y, valid(t)};
        t += 1.0 / 30;
        return true;
    }
    void flush() override { ++flushes; }
};

Genes trot() { return named_gait("trot"); }  // T = 600 ms: a trial is 4.2 s

}  // namespace

TEST_CASE("trial runner: a normal trial runs 7T and is scored") {
    ScriptedRobot robot;
    GeneratedStream poses;
    poses.pos = [](double t) { return std::pair{100 + 20 * t, 200.0}; };
    gl::config::TrialConfig tc;
    gl::config::FitnessConfig fc;
    TrialRunner runner(tc, fc, robot, poses);
    TrialRecord r = runner.run(trot(), {1, 3, 2, 1, -1});
    REQUIRE(r.valid);
    CHECK(robot.calls == std::vector<std::string>{"hold", "set_gait", "start", "done"});
    CHECK(robot.cycles == 7);
    CHECK(robot.direction == -1);
    CHECK(poses.flushes == 1);
    CHECK_FALSE(r.non_motion);
    CHECK(r.metrics.duration_s == doctest::Approx(4.2).epsilon(0.01));
    CHECK(r.metrics.d_mm == doctest::Approx(84).epsilon(0.01));
    CHECK(r.w_mj == 1234.0);
    CHECK(r.charge_mas == 200.0);
    CHECK(r.end_reason == "cycles_done");
    CHECK(r.label.gait == 3);
    CHECK(r.score == doctest::Approx(fitness_score(r.metrics, 1234.0, fc)));
    CHECK(r.score > 0);
}

TEST_CASE("trial runner: non-motion stops the robot early and still scores") {
    ScriptedRobot robot;
    GeneratedStream poses;
    poses.pos = [](double t) { return std::pair{300 + 0.3 * std::sin(7 * t), 200.0}; };  // trembling in place
    gl::config::TrialConfig tc;
    TrialRunner runner(tc, {}, robot, poses);
    TrialRecord r = runner.run(named_gait("walk"), {1, 1, 1, 1, 1});  // 7T = 8.4 s
    REQUIRE(r.valid);
    CHECK(r.non_motion);
    CHECK(r.end_reason == "non_motion");
    CHECK(robot.calls == std::vector<std::string>{"hold", "set_gait", "start", "stop", "done"});
    CHECK(r.metrics.duration_s == doctest::Approx(tc.non_motion_window_s).epsilon(0.03));
    CHECK(r.score == 0.0);
}

TEST_CASE("trial runner: a robot that moves after a slow start is not stopped") {
    ScriptedRobot robot;
    GeneratedStream poses;
    // Still for 1.5 s (less than the window), then walks.
    poses.pos = [](double t) { return std::pair{t < 1.5 ? 100.0 : 100 + 30 * (t - 1.5), 200.0}; };
    TrialRunner runner({}, {}, robot, poses);
    TrialRecord r = runner.run(trot(), {1, 1, 1, 1, 1});
    REQUIRE(r.valid);
    CHECK_FALSE(r.non_motion);
}

TEST_CASE("trial runner: measurement failures give invalid trials with the reason") {
    gl::config::TrialConfig tc;
    auto walking = [](double t) { return std::pair{100 + 20 * t, 200.0}; };
    SUBCASE("link lost") {
        ScriptedRobot robot;
        robot.throw_link_lost = true;
        GeneratedStream poses;
        poses.pos = walking;
        TrialRecord r = TrialRunner(tc, {}, robot, poses).run(trot(), {});
        CHECK_FALSE(r.valid);
        CHECK(r.reason.find("link lost") != std::string::npos);
        CHECK(robot.calls.back() == "stop");
    }
    SUBCASE("battery low reported in TRIAL_DONE") {
        ScriptedRobot robot;
        robot.outcome.failure = "battery low: 5.6 V";
        GeneratedStream poses;
        poses.pos = walking;
        TrialRecord r = TrialRunner(tc, {}, robot, poses).run(trot(), {});
        CHECK_FALSE(r.valid);
        CHECK(r.reason == "battery low: 5.6 V");
    }
    SUBCASE("energy sensor missing (W = 0)") {
        ScriptedRobot robot;
        robot.outcome.energy_mj = 0;
        GeneratedStream poses;
        poses.pos = walking;
        TrialRecord r = TrialRunner(tc, {}, robot, poses).run(trot(), {});
        CHECK_FALSE(r.valid);
        CHECK(r.reason.find("energy sensor") != std::string::npos);
    }
    SUBCASE("pose stream ends (camera unplugged)") {
        ScriptedRobot robot;
        GeneratedStream poses;
        poses.pos = walking;
        poses.end_s = 2.0;
        TrialRecord r = TrialRunner(tc, {}, robot, poses).run(trot(), {});
        CHECK_FALSE(r.valid);
        CHECK(r.reason.find("tracking lost") != std::string::npos);
        CHECK(robot.calls.back() == "stop");
    }
    SUBCASE("LED lost for a second") {
        ScriptedRobot robot;
        GeneratedStream poses;
        poses.pos = walking;
        poses.valid = [](double t) { return t < 1.0 || t > 2.0; };
        TrialRecord r = TrialRunner(tc, {}, robot, poses).run(trot(), {});
        CHECK_FALSE(r.valid);
        CHECK(r.reason.find("tracking lost") != std::string::npos);
        CHECK(r.track.size() > 100);  // the track is kept for the journal
    }
}

namespace {

// A robot filmed by a camera `latency_s` late, on one clock (the stream's, PoseStream::now_s):
// frames exposed every 1/30 s reach the host latency_s later, stamped then; the LED stands at
// x = 100 until START_TRIAL, then moves at 100 mm/s for the trial's 7 T and stands again.
struct LateCameraRig : TrialRobot, gl::vision::PoseStream {
    explicit LateCameraRig(double latency) : latency_s(latency) {}
    double latency_s, now = 0, start = NAN, trial_s = 0;
    int64_t k = 0;
    double x_at(double exposure) const {
        if (!(exposure > start)) return 100;
        return 100 + 100 * std::min(exposure - start, trial_s);
    }
    void hold_start_pose(double settle_s) override { now += settle_s; }
    void set_gait(const Genes& g) override { trial_s = 7 * g.T_ms() / 1000; }
    void start_trial(int, int) override {
        now += 0.004;  // the START_TRIAL round trip
        start = now;
    }
    TrialOutcome wait_trial_done(double) override { return {"", 1000.0, 100.0, trial_s, "cycles_done", ""}; }
    void stop() noexcept override {}
    bool next(gl::vision::PoseSample& out, double) override {
        const double exposure = double(k++) / 30, delivered = exposure + latency_s;
        now = std::max(now, delivered);
        out = {delivered, x_at(exposure), 200.0, true};
        return true;
    }
    void flush() override {
        while (double(k) / 30 + latency_s < now) ++k;  // the frames delivered so far are gone
    }
    double now_s() const override { return now; }
};

}  // namespace

TEST_CASE("trial runner: a camera 120 ms late gives the trial of a camera without delay, and the delay measured") {
    auto trial = [](double latency_s) {
        LateCameraRig rig(latency_s);
        TrialRunner runner({}, {}, rig, rig);
        return runner.run(trot(), {1, 1, 1, 1, 1});  // 7 T = 4.2 s: 420 mm at 100 mm/s
    };
    const TrialRecord none = trial(0), late = trial(0.12);
    REQUIRE(none.valid);
    REQUIRE(late.valid);
    // The last frame in which the LED still stood: less than a frame period after the delay.
    CHECK(none.latency_s >= 0);
    CHECK(none.latency_s < 1.0 / 30);
    CHECK(late.latency_s >= 0.12 - 1.0 / 30);
    CHECK(late.latency_s < 0.12 + 1.0 / 30);
    // The whole trial is in the window: its start at x = 100, its 420 mm, its 7 T.
    for (const TrialRecord* r : {&none, &late}) {
        CHECK(std::abs(r->track.front().x_mm - 100) <= TrialRunner::kOnsetMm);  // a frame of the robot standing
        CHECK(r->metrics.d_mm == doctest::Approx(420).epsilon(0.01));
        CHECK(r->metrics.duration_s == doctest::Approx(4.2).epsilon(0.01));
    }
    CHECK(late.score == doctest::Approx(none.score).epsilon(0.02));
}
