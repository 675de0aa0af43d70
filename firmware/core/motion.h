// The whole robot's joint angles: scheduler + foot path + IK for the four legs, plus the back.
#pragma once
#include <stdint.h>
#include "core/five_bar_ik.h"
#include "core/foot_path.h"
#include "core/hal.h"
#include "core/types.h"
#include "protocol/messages.h"

namespace gl {

// Joint angles (radians) of the gait at time t: angles_rad[2i] = front motor and [2i+1] = rear
// motor of leg i (spec §1 order), [8] = back bend. Returns ok, or the first leg's IK failure; a
// failing leg's two angles are left untouched (the caller keeps its previous pose there) while
// the other legs and the back are still written.
IkStatus gait_pose(const Gait& g, const RobotConfig& cfg, float t_ms, int8_t direction,
                   float angles_rad[hal::kServoCount]);

// Joint angles for explicit foot targets (e.g. a start pose or a host-commanded posture), same
// layout and failure rule as gait_pose.
IkStatus foot_pose(const RobotConfig& cfg, const FootTarget feet[kLegCount], float back_rad,
                   float angles_rad[hal::kServoCount]);

// ---- Integer form for the control tick --------------------------------------------------------
// Everything of gait_pose that only changes with the gait or the geometry, prepared once from
// the wire records (prepare_motion_q, at trial start), so that a tick computes a leg or the back
// in integers only, the IK included.
struct MotionPlanQ {
    GaitQ gait;
    FootPathQ path;
    uint32_t back_amp_q16;  // A_b in Q16 rad
};
// False when the gait is outside the validity ranges (see prepare_gait_q).
bool prepare_motion_q(const proto::GaitWire& g, const proto::GeometryWire& geo, MotionPlanQ& out);

// Foot target of leg at cycle phase cyc (Q16) through the IK (the caller's solver): the two
// motor angles in Q16 rad (see angle_rad_to_q16), untouched unless ok. Matches gait_pose's
// angles for the same time within the tolerance stated at GaitQ and FootPathQ (~0.02 mm at the
// foot).
IkStatus leg_pose_q(const MotionPlanQ& m, FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geometry, uint8_t leg,
                    uint16_t cyc_q16, int8_t direction, int32_t& front_q16, int32_t& rear_q16);

// Back bend of the plan at cyc, Q16 rad.
inline int32_t back_pose_q(const MotionPlanQ& m, uint16_t cyc_q16) {
    return back_bend_q16(m.gait, m.back_amp_q16, cyc_q16);
}

}  // namespace gl
