#include "twin/servo_model.h"

#include <algorithm>
#include <cmath>

namespace gl::twin {

ServoSpec ServoSpec::mg90s() {
    ServoSpec s{};
    s.name = "MG90S";
    // Tower Pro MG90S data sheet: 1.8 kgf*cm at 4.8 V = 0.1765 N*m; 0.1 s / 60 deg at 4.8 V;
    // dead band width 5 us; 13.4 g.
    s.stall_torque_nm = 1.8 * 9.80665 / 100.0;
    s.no_load_speed_rad_s = (M_PI / 3.0) / 0.1;
    s.deadband_us = 5.0;
    // Full torque at ~3 deg of error beyond the dead band (hobby servos saturate within a few
    // degrees); kd near critical damping of the armature below.
    s.kp_nm_per_rad = s.stall_torque_nm / (3.0 * M_PI / 180.0);
    s.kd_nm_s_per_rad = 0.02;
    // ~1e-8 kg*m^2 rotor through a ~1:150 gear train: ~2e-4 kg*m^2. Gives ~12 ms to reach
    // no-load speed at stall torque, in line with filmed servo step responses.
    s.armature_kg_m2 = 2.0e-4;
    s.friction_nm = 0.004;
    // Not in the data sheet; typical bench figures for MG90S at 5 V.
    s.idle_ma = 8.0;
    s.no_load_ma = 120.0;
    s.stall_ma = 700.0;
    s.min_pulse_us = 500.0;
    s.max_pulse_us = 2500.0;
    s.mass_g = 13.4;
    return s;
}

ServoSpec ServoSpec::vex393_5v() {
    ServoSpec s{};
    s.name = "VEX 393 (5 V)";
    // VEX 393 motor (torque gearing) at 7.2 V: stall 1.67 N*m, 100 rpm free, stall 4.8 A, free
    // 0.37 A. A DC motor's stall torque, stall current and free speed scale with voltage, so at
    // the 5 V servo bus they are x 5/7.2 (free current roughly unchanged -> kept at 0.3 A).
    const double k = 5.0 / 7.2;
    s.stall_torque_nm = 1.67 * k;
    s.no_load_speed_rad_s = 100.0 * 2.0 * M_PI / 60.0 * k;
    s.deadband_us = 5.0;  // the Motor Controller 29 + position loop, taken like a servo
    s.kp_nm_per_rad = s.stall_torque_nm / (5.0 * M_PI / 180.0);
    s.kd_nm_s_per_rad = 0.15;
    s.armature_kg_m2 = 2.0e-3;
    s.friction_nm = 0.03;
    s.idle_ma = 5.0;
    s.no_load_ma = 300.0;
    s.stall_ma = 4800.0 * k;
    s.min_pulse_us = 500.0;
    s.max_pulse_us = 2500.0;
    s.mass_g = 90.0;  // VEX 393 with its clutch and mounting, ~ 90 g
    return s;
}

ServoDrive servo_drive(const ServoSpec& s, double target_rad, double q_rad, double w_rad_s, double half_deadband_rad,
                       bool limp) {
    if (limp) return {0.0, s.idle_ma};
    const double e = target_rad - q_rad;
    double e_eff = 0.0;
    if (e > half_deadband_rad) e_eff = e - half_deadband_rad;
    else if (e < -half_deadband_rad) e_eff = e + half_deadband_rad;
    double tau = s.kp_nm_per_rad * e_eff - s.kd_nm_s_per_rad * w_rad_s;
    // Inside the dead band the motor is switched off: no damping term either.
    if (e_eff == 0.0) tau = 0.0;

    const double speed_frac = std::min(std::fabs(w_rad_s) / s.no_load_speed_rad_s, 1.0);
    double limit = s.stall_torque_nm;
    if (tau * w_rad_s > 0.0) limit = s.stall_torque_nm * (1.0 - speed_frac);
    tau = std::clamp(tau, -limit, limit);

    const double current = s.idle_ma + (s.stall_ma - s.idle_ma) * std::fabs(tau) / s.stall_torque_nm +
                           (e_eff != 0.0 ? (s.no_load_ma - s.idle_ma) * speed_frac : 0.0);
    return {tau, current};
}

}  // namespace gl::twin
