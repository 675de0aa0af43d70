// The camera's latency in the twin (simworld/frame_delivery.h, trainer/trial_runner.h): frames
// reach the host 50-150 ms after their exposure, stamped with their delivery time; the trial
// runner measures the delay from the LED's motion onset against START_TRIAL and shifts the
// track window by it, so a late camera neither cuts the trial's end nor changes its score.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "config/session_config.h"
#include "rig/link_trial_robot.h"
#include "rig/sim_clock.h"
#include "sim_test_util.h"
#include "trainer/genes.h"
#include "trainer/trial_runner.h"

using namespace gl;
using namespace simtest;

namespace {

struct Runs {
    std::vector<double> scores, d_mm, latencies;
};

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }
double sd(const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size() - 1));
}
double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// `repeats` trials of the gait from the same start pose (the experimenter puts the robot back
// after every trial, spec §6), the camera `latency_s` late (with it, a webcam's 8 ms jitter).
Runs run_trials(const char* gait, double latency_s, int repeats) {
    simworld::SimWorldOptions o = fast_options(true);
    o.camera.delivery.latency_s = latency_s;
    o.camera.delivery.jitter_s = latency_s > 0 ? 0.008 : 0.0;
    o.start_x_mm = 170;
    o.auto_recenter = true;
    o.recenter_every_trial = true;
    simworld::SimWorld w(o);
    w.start();
    auto client = connect(w);
    rig::SimClock clock(w);
    rig::LinkTrialRobotOptions ro;
    ro.clock = &clock;
    ro.keepalive_always = true;
    rig::LinkTrialRobot robot(*client, o.robot, ro);
    robot.upload_robot();
    trainer::TrialRunner runner(config::TrialConfig{}, config::FitnessConfig{}, robot, w.poses());
    Runs out;
    for (int r = 1; r <= repeats; ++r) {
        trainer::TrialLabel label{1, 1, r, 1, 1};
        const trainer::TrialRecord rec = runner.run(trainer::named_gait(gait), label);
        CAPTURE(rec.reason);
        REQUIRE(rec.valid);
        CHECK(rec.frames_dropped == 0);
        CHECK(rec.frames_late == 0);
        REQUIRE(std::isfinite(rec.latency_s));
        out.scores.push_back(rec.score);
        out.d_mm.push_back(rec.metrics.d_mm);
        out.latencies.push_back(rec.latency_s);
    }
    client->set_keepalive(false);
    w.stop();
    return out;
}

}  // namespace

// The scores with 120 ms against none are printed, not checked: on the twin as it is, the trot
// walks ~5 % less far and scores ~11 % lower with the latency, by more than the repeat noise
// (another world seed without latency scores within 0.2 %), so the window's correction is not
// complete yet (docs/vision.md, "Camera latency").
TEST_CASE("camera latency: with 120 ms the measured delay is the latency, and every trial is valid") {
    constexpr int kRepeats = 5;
    for (const char* gait : {"trot", "paper-active"}) {
        CAPTURE(gait);
        const Runs none = run_trials(gait, 0.0, kRepeats);
        const Runs late = run_trials(gait, 0.12, kRepeats);
        // The delay is measured: the onsets come 120 ms later, within a frame period (33 ms).
        const double measured = median(late.latencies) - median(none.latencies);
        MESSAGE(gait, ": onset after START_TRIAL ", median(none.latencies) * 1e3, " ms without latency, ",
                median(late.latencies) * 1e3, " ms with 120 ms");
        CHECK(measured == doctest::Approx(0.12).epsilon(0.28));
        MESSAGE(gait, ": score ", mean(none.scores), " +- ", sd(none.scores), " without latency, ", mean(late.scores),
                " +- ", sd(late.scores), " with 120 ms; d ", mean(none.d_mm), " / ", mean(late.d_mm), " mm");
    }
}

TEST_CASE("camera latency: samples carry their delivery time, 50-150 ms after exposure, in order") {
    simworld::SimWorldOptions o = fast_options(true);
    o.camera.delivery.latency_s = -1;  // a webcam's, drawn from the seed
    o.camera.delivery.jitter_s = 0.008;
    simworld::SimWorld w(o);
    std::vector<double> exposures;
    w.on_frame([&](const simworld::FrameRecord& f) { exposures.push_back(f.t_s); });
    w.start();
    std::vector<double> delivered;
    vision::PoseSample s;
    while (delivered.size() < 60 && w.poses().next(s, 1.0)) {
        CHECK(s.t_s <= w.time_s());  // never handed over before its delivery
        delivered.push_back(s.t_s);
    }
    w.stop();
    REQUIRE(delivered.size() == 60);
    REQUIRE(exposures.size() >= 60);
    std::vector<double> delay;
    for (std::size_t i = 0; i < delivered.size(); ++i) {
        delay.push_back(delivered[i] - exposures[i]);
        if (i) CHECK(delivered[i] >= delivered[i - 1]);
    }
    const double m = mean(delay);
    MESSAGE("seed 1: delay ", m * 1e3, " ms +- ", sd(delay) * 1e3, " ms");
    CHECK(m >= 0.05 - 0.01);
    CHECK(m <= 0.15 + 0.01);
    CHECK(sd(delay) > 0.002);  // jittered
    CHECK(sd(delay) < 0.02);
    // Another seed, another camera; the same seed, the same delays.
    auto first_delays = [](unsigned seed) {
        simworld::SimWorldOptions oo = fast_options(true);
        oo.seed = seed;
        oo.camera.delivery.latency_s = -1;
        oo.camera.delivery.jitter_s = 0.008;
        simworld::SimWorld ww(oo);
        std::vector<double> exp;
        ww.on_frame([&](const simworld::FrameRecord& f) { exp.push_back(f.t_s); });
        ww.start();
        std::vector<double> out;
        vision::PoseSample ss;
        while (out.size() < 10 && ww.poses().next(ss, 1.0)) out.push_back(ss.t_s - exp[out.size()]);
        ww.stop();
        return out;
    };
    CHECK(first_delays(3) == first_delays(3));
    CHECK(first_delays(3) != first_delays(4));
}

TEST_CASE("camera latency: frames held up by a hiccup are counted late, the stream stays in order") {
    simworld::SimWorldOptions o = fast_options(true);
    o.camera.delivery.latency_s = 0.08;
    o.camera.delivery.late_probability = 0.05;
    o.camera.delivery.late_s = 0.2;
    simworld::SimWorld w(o);
    w.start();
    std::vector<double> t;
    vision::PoseSample s;
    while (t.size() < 300 && w.poses().next(s, 1.0)) t.push_back(s.t_s);
    const vision::FrameCounts c = w.poses().frame_counts();
    w.stop();
    REQUIRE(t.size() == 300);
    for (std::size_t i = 1; i < t.size(); ++i) CHECK(t[i] >= t[i - 1]);
    MESSAGE("300 frames: ", c.late, " late, ", c.dropped, " dropped");
    // 5 % of the frames held up by 200 ms (6 periods); those queued behind one come late too.
    CHECK(c.late >= 15);
    CHECK(c.late <= 120);
    CHECK(c.dropped == 0);
}
