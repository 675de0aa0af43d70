// Helpers shared by the twin tests: the paper's gaits and the 100 Hz test drive path
// (gl::gait_pose + angle_to_pulse_us; the real loop is the emulated firmware).
#pragma once
#include <cmath>

#include "core/motion.h"
#include "core/servo_map.h"
#include "twin/twin.h"

namespace twin_test {

// spec §3: the paper's final gaits in percent, T in centiseconds; stride 35 mm (spec §1).
inline gl::Gait paper_gait(bool active_back) {
    const float a[11] = {79, 58, 56, 13, 30, 13, 43, 20, 52, 8, 50};
    const float p[11] = {95, 61, 46, 31, 42, 11, 0, 26, 96, 0, 0};
    const float* v = active_back ? a : p;
    gl::Gait g{};
    g.period_ms = v[0] * 10.0f;
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = v[1 + 2 * i] / 100.0f;
        g.duty[i] = v[2 + 2 * i] / 100.0f;
    }
    g.stride_mm = 35.0f;
    return g;
}

inline void pulses_for_angles(const gl::RobotConfig& cfg, const float angles[9], uint16_t us[9]) {
    for (int ch = 0; ch < 9; ++ch) us[ch] = gl::angle_to_pulse_us(cfg.servo[ch], angles[ch]);
}

inline void gait_pulses(const gl::Gait& g, const gl::RobotConfig& cfg, double t_s, float angles[9], uint16_t us[9]) {
    gl::gait_pose(g, cfg, static_cast<float>(t_s * 1000.0), 1, angles);
    pulses_for_angles(cfg, angles, us);
}

struct TrialResult {
    gl::twin::LedPose start, end;
    double energy_j, charge_mas;
    bool fell;
};

// Starts the gait's t = 0 pose at (150, 200) mm heading +x, then plays `cycles` periods at 100 Hz.
inline TrialResult play_gait(gl::twin::Twin& twin, const gl::Gait& g, int cycles) {
    const auto& cfg = twin.options().robot;
    float angles[9] = {};
    uint16_t us[9];
    gait_pulses(g, cfg, 0.0, angles, us);
    twin.set_servo_pulses(us);
    twin.reset_pose(150, 200, 0);
    TrialResult r{};
    r.start = twin.led_pose();
    const double trial_s = cycles * g.period_ms / 1000.0;
    while (twin.time_s() < trial_s - 1e-9) {
        gait_pulses(g, cfg, twin.time_s(), angles, us);
        twin.set_servo_pulses(us);
        twin.step(0.01);
        r.fell = r.fell || twin.fallen();
    }
    r.end = twin.led_pose();
    r.energy_j = twin.energy_j();
    r.charge_mas = twin.charge_mas();
    return r;
}

}  // namespace twin_test
