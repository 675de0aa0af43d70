// The electro-mechanical model of one hobby servo: what torque its position loop applies to the
// joint and what current it draws from the servo supply while doing so. Pure functions of the
// servo's state, so they are unit-tested without MuJoCo; the Twin calls them every physics step.
//
// Model (docs/twin.md, "Servos"):
//  - position loop: tau = kp * e' - kd * w, where e' is the angle error with the dead band
//    removed (|e| <= deadband/2 gives no drive at all, as in the real servo's comparator);
//  - DC motor limit: while the torque drives the motion it cannot exceed the linear
//    torque-speed line stall * (1 - |w| / w_no_load), so the joint never runs faster than the
//    data-sheet speed; braking torque is limited by the stall torque;
//  - supply current: idle + (stall - idle) * |tau| / stall_torque
//                           + (no_load - idle) * min(|w| / w_no_load, 1).
#pragma once

namespace gl::twin {

struct ServoSpec {
    const char* name;
    double stall_torque_nm;      // at the supply voltage of docs/twin.md
    double no_load_speed_rad_s;  // data-sheet speed (MG90S: 60 deg in 0.1 s)
    double deadband_us;          // full width of the dead band in pulse microseconds
    double kp_nm_per_rad;        // position loop gain before the torque limit
    double kd_nm_s_per_rad;      // velocity feedback of the loop
    double armature_kg_m2;       // rotor inertia reflected through the gearbox
    double friction_nm;          // gear-train dry friction (MuJoCo frictionloss)
    double idle_ma;              // pulses present, motor off (inside the dead band)
    double no_load_ma;           // running free at no-load speed
    double stall_ma;             // at stall torque
    double min_pulse_us;         // the servo's own accepted pulse range; outside it is clamped
    double max_pulse_us;
    double mass_g;

    static ServoSpec mg90s();      // the eight leg servos (paper section 2)
    static ServoSpec vex393_5v();  // the back motor (paper: VEX EDR 393), run from 5 V
};

struct ServoDrive {
    double torque_nm;   // applied to the joint (sign of the joint axis)
    double current_ma;  // drawn from the servo supply
};

// One servo at joint angle q (rad), speed w (rad/s), commanded target (rad), dead band half
// width in radians (deadband_us / 2 converted with the channel's us_per_rad). limp = no pulses:
// no torque, idle current only.
ServoDrive servo_drive(const ServoSpec& s, double target_rad, double q_rad, double w_rad_s, double half_deadband_rad,
                       bool limp);

}  // namespace gl::twin
