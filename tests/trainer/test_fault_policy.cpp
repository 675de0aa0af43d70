// The classification of finished attempts (fault_policy.h) on the reason texts the trial runner
// and rig/link_trial_robot.cpp write, and the battery trend (battery_monitor.h).
#include <doctest/doctest.h>
#include <cmath>
#include "trainer/battery_monitor.h"
#include "trainer/fault_policy.h"

using namespace gl::trainer;

namespace {
TrialRecord failed(const std::string& reason, const std::string& end_reason = "") {
    TrialRecord r;
    r.label.gait = 1;
    r.valid = false;
    r.reason = reason;
    r.end_reason = end_reason;
    return r;
}
TrialRecord scored(int gait, bool non_motion) {
    TrialRecord r;
    r.label.gait = gait;
    r.valid = true;
    r.non_motion = non_motion;
    return r;
}
}  // namespace

TEST_CASE("fault policy: each reason text maps to its fault and pause") {
    gl::config::FaultConfig cfg;
    struct Case {
        const char* reason;
        const char* end_reason;
        FaultKind fault;
        Condition pause;
    };
    const Case cases[] = {
        {"trial ended by the firmware: low_battery", "low_battery", FaultKind::battery, Condition::battery},
        {"battery low: 5.4 V (simulated)", "cycles_done", FaultKind::battery, Condition::battery},
        {"board reset during the trial", "", FaultKind::board_reset, Condition::none},
        {"link lost: not connected to /dev/ttyACM0", "", FaultKind::link, Condition::board},
        {"link lost during the trial", "", FaultKind::link, Condition::board},
        {"trial ended by the firmware: failsafe", "failsafe", FaultKind::link, Condition::board},
        {"no TRIAL_DONE within 13.4 s", "", FaultKind::link, Condition::board},
        {"tracking lost: no pose sample for 1 s", "", FaultKind::camera, Condition::camera},
        {"tracking lost: 80 of 252 samples invalid", "completed", FaultKind::led_lost, Condition::none},
        {"over-current: the firmware ended the trial (peak 3120 mA)", "over_current", FaultKind::over_current,
         Condition::none},
        {"energy sensor: W = 0 mJ", "completed", FaultKind::none, Condition::none},
        {"no current samples (sensor missing?)", "completed", FaultKind::none, Condition::none},
    };
    for (const auto& c : cases) {
        CAPTURE(c.reason);
        FaultPolicy p(cfg);
        Verdict v = p.classify(failed(c.reason, c.end_reason));
        CHECK(v.fault == c.fault);
        CHECK(v.pause == c.pause);
        CHECK_FALSE(v.invalidate);
    }
}

TEST_CASE("fault policy: streaks count repeats of a symptom and a good trial ends them") {
    gl::config::FaultConfig cfg;  // non-motion 3 gaits, LED 2, over-current 2
    FaultPolicy p(cfg);
    // One gait that never moves is a bad gait, however often it is tried.
    for (int i = 0; i < 5; ++i) CHECK(p.classify(scored(4, true)).fault == FaultKind::none);
    CHECK(p.classify(scored(5, true)).fault == FaultKind::none);  // the second gait
    Verdict v = p.classify(scored(6, true));                      // the third
    CHECK(v.fault == FaultKind::stuck);
    CHECK(v.invalidate);
    CHECK(v.pause == Condition::fallen);
    CHECK(v.in_a_row == 3);
    // A moving trial in between starts the count again.
    p.reset_streaks();
    p.classify(scored(7, true));
    p.classify(scored(8, true));
    p.classify(scored(9, false));
    CHECK(p.classify(scored(10, true)).fault == FaultKind::none);
    // The homing gait walked between them: the robot is neither stuck nor fallen.
    p.reset_streaks();
    p.classify(scored(12, true));
    p.classify(scored(13, true));
    p.robot_walked();
    CHECK(p.classify(scored(14, true)).fault == FaultKind::none);
    CHECK(p.classify(scored(15, true)).fault == FaultKind::none);
    CHECK(p.classify(scored(16, true)).fault == FaultKind::stuck);  // three more without a walk
    // Over-current: twice in a row pauses, a good trial between resets.
    CHECK(p.classify(failed("over-current: x", "over_current")).pause == Condition::none);
    p.classify(scored(11, false));
    CHECK(p.classify(failed("over-current: x", "over_current")).pause == Condition::none);
    CHECK(p.classify(failed("over-current: x", "over_current")).pause == Condition::jammed);
}

TEST_CASE("battery monitor: the trend of the mean under load predicts the next trial, a low reading at rest pauses") {
    gl::config::FaultConfig cfg;  // low 4500 at rest, margin 100 over the 4300 cut-off
    BatteryMonitor m(cfg);
    const std::string summary = "frames=100 mean_ma=400 peak_ma=800 min_bus_mv=4412 mean_bus_mv=4612";
    CHECK(BatteryMonitor::summary_figure(summary, "min_bus_mv") == 4412);
    CHECK(BatteryMonitor::summary_figure(summary, "mean_bus_mv") == 4612);
    CHECK_FALSE(BatteryMonitor::summary_figure("analytic model: mean power 900 mW", "mean_bus_mv"));
    CHECK_FALSE(BatteryMonitor::summary_figure("frames=0 mean_ma=0 min_bus_mv=0 mean_bus_mv=0", "mean_bus_mv"));
    CHECK(std::isnan(m.predicted_next_min_mv()));
    for (int mv : {4700, 4650, 4600}) m.trial_finished("frames=1 min_bus_mv=1 mean_bus_mv=" + std::to_string(mv));
    CHECK(m.predicted_next_min_mv() == doctest::Approx(4550));
    CHECK_FALSE(m.check(BatteryReading{4900, true}));
    m.trial_finished("frames=1 min_bus_mv=1 mean_bus_mv=4550");
    m.trial_finished("frames=1 min_bus_mv=1 mean_bus_mv=4500");
    m.trial_finished("frames=1 min_bus_mv=1 mean_bus_mv=4450");
    CHECK(m.predicted_next_min_mv() == doctest::Approx(4400));
    CHECK_FALSE(m.check(BatteryReading{4900, true}));  // 4400 is not below 4300 + 100
    m.trial_finished("frames=1 min_bus_mv=1 mean_bus_mv=4400");
    auto why = m.check(BatteryReading{4900, true});
    REQUIRE(why);
    CHECK(why->find("4.35 V under load") != std::string::npos);
    // A single sample with the servos on (holding, slewing) is a sag, not a flat battery.
    BatteryMonitor fresh_on(cfg);
    CHECK_FALSE(fresh_on.check(BatteryReading{4100, true}));
    // At rest below the low limit: at once, whatever the trend.
    BatteryMonitor fresh(cfg);
    auto low = fresh.check(BatteryReading{4480, false});
    REQUIRE(low);
    CHECK(*low == "battery low: 4.48 V (at rest, limit 4.5 V)");
    // Recovery: resume_mv (4800) for recover_s (10 s) without a dip.
    CHECK_FALSE(fresh.recovered(BatteryReading{4900, false}, 100));
    CHECK_FALSE(fresh.recovered(BatteryReading{4790, false}, 105));  // a dip starts the time again
    CHECK_FALSE(fresh.recovered(BatteryReading{4900, false}, 106));
    CHECK_FALSE(fresh.recovered(BatteryReading{4900, false}, 115.9));
    CHECK(fresh.recovered(BatteryReading{4900, false}, 116));
}
