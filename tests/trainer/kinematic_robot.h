// A kinematic stand-in for the robot and the camera, for the homing and arena-keeper tests: a
// differential-drive body (each side's stride scaled by the steering, -100..100 %) in an arena
// with walls, filmed at 30 fps without noise. Each cycle of a trial moves each side by
// stride * scale * direction; the body turns by the difference over the track width. A wall
// stops the body (the LED stays `body_mm` from it). stuck: the feet slip, nothing moves.
// reverse_others: every gait but the homing gait (the trot) walks backwards under "forward",
// as a GA gait may.
#pragma once
#include <algorithm>
#include <cmath>
#include "trainer/genes.h"
#include "trainer/robot_interface.h"
#include "vision/pose_stream.h"

namespace gl::trainer::test {

struct KinematicRobot : TrialRobot, vision::PoseStream {
    double x = 300, y = 200, heading = 0;  // LED position (mm), forward direction (rad)
    double stride_mm = 30;                 // per cycle at 100 % both sides
    double track_mm = 200;                 // turn in place: 2 * stride / track rad per cycle (0.3)
    double length_mm = 600, width_mm = 400, body_mm = 95;
    double drift_rad_per_cycle = 0;  // the gait's own curve
    bool stuck = false;
    bool reverse_others = false;
    bool reversed = false;  // the gait set now walks backwards
    double left = 100, right = 100;
    double t = 0;
    int trials = 0, cycles_walked = 0;
    int pending_cycles = 0, pending_dir = 1;

    void set_steering(double l, double r) override {
        left = l;
        right = r;
    }
    void hold_start_pose(double s) override { t += s; }
    void set_gait(const Genes& g) override { reversed = reverse_others && !(g == named_gait("trot")); }
    void start_trial(int cycles, int direction) override {
        pending_cycles = cycles;
        pending_dir = direction;
        ++trials;
    }
    TrialOutcome wait_trial_done(double) override {
        const int sub = 20;
        for (int c = 0; c < pending_cycles; ++c)
            for (int k = 0; k < sub; ++k) {
                if (stuck) continue;
                const int dir = reversed ? -pending_dir : pending_dir;
                const double sl = dir * stride_mm * left / 100 / sub;
                const double sr = dir * stride_mm * right / 100 / sub;
                heading += (sr - sl) / track_mm + drift_rad_per_cycle / sub;
                const double v = (sl + sr) / 2;
                x = std::clamp(x + v * std::cos(heading), body_mm, length_mm - body_mm);
                y = std::clamp(y + v * std::sin(heading), body_mm, width_mm - body_mm);
            }
        cycles_walked += pending_cycles;
        t += pending_cycles * 0.6;
        TrialOutcome o;
        o.energy_mj = 150.0 * pending_cycles;
        o.duration_s = pending_cycles * 0.6;
        o.end_reason = "cycles_done";
        pending_cycles = 0;
        return o;
    }
    void stop() noexcept override {}
    bool next(vision::PoseSample& s, double) override {
        t += 1.0 / 30;
        s = {t, x, y, true};
        return true;
    }
    void flush() override {}
};

}  // namespace gl::trainer::test
