#include "core/motion.h"

#include "core/fast_math.h"
#include "core/gait_scheduler.h"
#include "core/servo_map.h"

namespace gl {

IkStatus foot_pose(const RobotConfig& cfg, const FootTarget feet[kLegCount], float back_rad,
                   float angles_rad[hal::kServoCount]) {
    IkStatus first = IkStatus::ok;
    FiveBarSolver ik;  // the four legs share the geometry: its constants once per pose
    for (uint8_t i = 0; i < kLegCount; ++i) {
        float front, rear;
        const IkStatus st = ik.ik(cfg.leg, feet[i].x_mm, feet[i].y_mm, front, rear);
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

bool prepare_motion_q(const proto::GaitWire& g, const proto::GeometryWire& geo, MotionPlanQ& out) {
    if (!prepare_gait_q(g, out.gait)) return false;
    prepare_foot_path_q(geo, g, out.path);
    // Validated to <= 90 deg; capped at 2 rad so the Q16 product cannot overflow.
    const int32_t amp = cdeg_to_q16(geo.back_amplitude_cdeg);
    out.back_amp_q16 = amp < 131072L ? static_cast<uint32_t>(amp) : 131072UL;
    return true;
}

IkStatus leg_pose_at_q(const MotionPlanQ& m, FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geometry, uint8_t leg,
                       PhaseQ ph, int16_t scale_q8, int32_t& front_q16, int32_t& rear_q16) {
    FootTargetQ t;
    foot_target_scaled_q(m.path, leg, ph, scale_q8, t);
    return ik.ik(leg_geometry, t.x_q8, t.y_q8, front_q16, rear_q16);
}

IkStatus leg_pose_scaled_q(const MotionPlanQ& m, FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geometry, uint8_t leg,
                           uint16_t cyc_q16, int16_t scale_q8, int32_t& front_q16, int32_t& rear_q16) {
    return leg_pose_at_q(m, ik, leg_geometry, leg, leg_phase_q(m.gait, leg, cyc_q16), scale_q8, front_q16, rear_q16);
}

IkStatus leg_pose_q(const MotionPlanQ& m, FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geometry, uint8_t leg,
                    uint16_t cyc_q16, int8_t direction, int32_t& front_q16, int32_t& rear_q16) {
    return leg_pose_scaled_q(m, ik, leg_geometry, leg, cyc_q16, direction < 0 ? -kScaleForwardQ8 : kScaleForwardQ8,
                             front_q16, rear_q16);
}

int16_t steer_leg_q(LegSteerQ& s, PhaseQ ph, int16_t target_q8) {
    const uint8_t q = path_quarter(ph);
    if ((q & 1) && s.quarter == q - 1) s.scale_q8 = target_q8;
    s.quarter = q;
    return s.scale_q8;
}

}  // namespace gl
