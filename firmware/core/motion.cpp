#include "core/motion.h"

#include "core/gait_scheduler.h"

namespace gl {

IkStatus foot_pose(const RobotConfig& cfg, const FootTarget feet[kLegCount], float back_rad,
                   float angles_rad[hal::kServoCount]) {
    IkStatus first = IkStatus::ok;
    for (uint8_t i = 0; i < kLegCount; ++i) {
        float front, rear;
        const IkStatus st = five_bar_ik(cfg.leg, feet[i].x_mm, feet[i].y_mm, front, rear);
        if (st != IkStatus::ok) {
            if (first == IkStatus::ok) first = st;
            continue;
        }
        angles_rad[2 * i] = front;
        angles_rad[2 * i + 1] = rear;
    }
    angles_rad[kBackServo] = back_rad;
    return first;
}

IkStatus gait_pose(const Gait& g, const RobotConfig& cfg, float t_ms, int8_t direction,
                   float angles_rad[hal::kServoCount]) {
    FootTarget feet[kLegCount];
    for (uint8_t i = 0; i < kLegCount; ++i)
        feet[i] = foot_target(cfg.path, g.stride_mm, g.duty[i], leg_phase(g, i, t_ms), direction);
    return foot_pose(cfg, feet, back_bend_rad(g, cfg.path, t_ms), angles_rad);
}

}  // namespace gl
