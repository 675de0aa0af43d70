// What the trial runner needs from the robot (spec §6). The board over the serial link
// (rig/link_trial_robot.h) and the analytic robot model (analytic_robot.h) implement it.
// Any failure of the measurement (link lost, board reset, low battery, sensor missing) is
// reported either by throwing TrialFailure or by TrialOutcome::failure; the runner turns both
// into an invalid trial that the session retries, never into a bad score.
#pragma once
#include <stdexcept>
#include <string>
#include "trainer/genes.h"

namespace gl::trainer {

class TrialFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Which attempt is about to run (for logs and for simulators that need a deterministic key).
struct TrialLabel {
    // All 1-based, as in the journal and trials.csv.
    int generation = 0;
    int gait = 0;  // session-wide gait index
    int repeat = 0;
    int attempt = 0;    // attempt number for this (gait, repeat), counting every journaled try
    int direction = 1;  // +1 forward, -1 backward
};

struct TrialOutcome {
    std::string failure;     // non-empty: the measurement failed (e.g. "battery low: 5.9 V")
    double energy_mj = 0;    // W of spec §4 (INA219 power integral)
    double charge_mas = 0;   // the paper's current sum (mA*s)
    double duration_s = 0;   // the firmware's trial duration
    std::string end_reason;  // e.g. "cycles_done", "stopped"
    std::string telemetry;   // short firmware telemetry summary, journaled as is
};

class TrialRobot {
public:
    virtual ~TrialRobot() = default;
    virtual void label(const TrialLabel&) {}
    // Put the robot in the start pose and hold it (blocks for settle_s).
    virtual void hold_start_pose(double settle_s) = 0;
    virtual void set_gait(const Genes& g) = 0;
    virtual void start_trial(int cycles, int direction) = 0;
    // Blocks until TRIAL_DONE (or the timeout: then throws TrialFailure).
    virtual TrialOutcome wait_trial_done(double timeout_s) = 0;
    // Stops the gait now (non-motion, or cleanup after a failure). Must not throw.
    virtual void stop() noexcept = 0;
    // Each side's stride scale in percent of the gait's, -100..100 (docs/protocol.md,
    // SET_STEERING): 100/100 the gait as it is, 100/50 a curve to the right, 100/-100 a turn in
    // place (clockwise from above), both multiplied by the trial's direction. Called before
    // start_trial it steers that trial from its start; during a trial the legs follow within a
    // gait cycle. Every trial's end restores 100/100. A robot that cannot steer accepts only
    // 100/100 (std::logic_error otherwise); std::invalid_argument outside -100..100.
    virtual void set_steering(double left_pct, double right_pct) {
        check_steering(left_pct, right_pct);
        if (left_pct != 100 || right_pct != 100) throw std::logic_error("this robot cannot steer");
    }
    // Every servo off now, whatever the robot was doing (a running trial ends). Must not throw.
    // A robot without servos to release stops.
    virtual void release() noexcept { stop(); }

protected:
    static void check_steering(double left_pct, double right_pct) {
        for (double v : {left_pct, right_pct})
            if (!(v >= -100 && v <= 100))
                throw std::invalid_argument("steering " + std::to_string(left_pct) + "/" + std::to_string(right_pct) +
                                            " %: each side's scale must be within -100..100");
    }
};

}  // namespace gl::trainer
