#include "core/defaults.h"

#include "core/five_bar_ik.h"

namespace gl {

bool set_standing_zero_angles(RobotConfig& cfg) {
    float front = 0.0f, rear = 0.0f;
    if (five_bar_ik(cfg.leg, cfg.path.x_offset_mm, -cfg.path.stance_height_mm, front, rear) !=
        IkStatus::ok)
        return false;
    for (uint8_t leg = 0; leg < kLegCount; ++leg) {
        cfg.servo[2 * leg].zero_angle_rad = front;
        cfg.servo[2 * leg + 1].zero_angle_rad = rear;
    }
    return true;
}

RobotConfig default_robot_config() {
    RobotConfig cfg;
    default_robot_config(cfg);
    return cfg;
}

void default_robot_config(RobotConfig& cfg) {
    cfg.robot_id = 1;
    cfg.leg.axis_separation_mm = 35.0f;
    cfg.leg.crank_mm = 42.0f;
    cfg.leg.distal_mm = 68.0f;
    cfg.leg.singularity_margin_deg = 5.0f;
    cfg.path.stance_height_mm = 80.0f;
    cfg.path.swing_height_mm = 15.0f;
    cfg.path.x_offset_mm = 0.0f;
    cfg.path.back_amplitude_deg = 20.0f;
    cfg.max_slew_deg_per_s = 600.0f;
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        ServoCalibration& s = cfg.servo[i];
        s.centre_us = 1500;
        s.direction = 1;
        s.us_per_rad = 2000.0f / 3.14159265f;  // 2000 us per 180 deg = 636.62 us/rad
        s.zero_angle_rad = 0.0f;               // the back: flat
        s.min_us = 600;
        s.max_us = 2400;
    }
    set_standing_zero_angles(cfg);  // the default standing pose is reachable (checked in tests)
}

}  // namespace gl
