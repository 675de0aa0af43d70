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
// The same with the leg's stride scale (foot_target_scaled_q's k, direction included).
IkStatus leg_pose_scaled_q(const MotionPlanQ& m, FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geometry, uint8_t leg,
                           uint16_t cyc_q16, int16_t scale_q8, int32_t& front_q16, int32_t& rear_q16);

// ---- Steering --------------------------------------------------------------------------------
// The side of leg i (spec §1 order LH, LF, RH, RF): 0 left, 1 right.
constexpr uint8_t steer_side(uint8_t leg) { return static_cast<uint8_t>(leg >> 1); }
// Where a leg is on its path, by the sign of its excursion dx from x_offset: 0 the first half of
// the stance (dx > 0 walking forward), 1 its second half (dx < 0), 2 the first half of the swing
// (dx < 0), 3 its second half (dx > 0). dx is 0 exactly at the middle of the stance and of the
// swing (the swing's x is antisymmetric about s = 1/2), and nowhere else.
constexpr uint8_t path_quarter(PhaseQ ph) {
    return static_cast<uint8_t>((ph.stance ? 0 : 2) | (ph.progress_q16 >= 0x8000u ? 1 : 0));
}
// A leg's stride scale and the quarter of its last frame. A leg takes its side's new scale on the
// frame where its foot has just passed x_offset (quarter 0 -> 1 or 2 -> 3 from one frame to the
// next): x = x_offset + k dx, and dx changed sign between the two frames, so the step there,
// |k_new dx_now - k_old dx_before| <= |dx_now| + |dx_before|, is no larger than the unsteered
// gait's own step over the same frame. A scale switched anywhere else would jump the foot by
// |k_new - k_old| |dx| (up to a whole stride for a reversal); a slewed scale would add its own
// motion to the gait's and exceed its fastest step. Each leg passes x_offset twice a cycle (one
// of its stance and swing lasts at least T/2, whose halves no 20 ms frame can skip), so a new
// value is in force on every leg within a cycle, and in stance and swing the feet of one side
// keep one speed between the switches.
struct LegSteerQ {
    int16_t scale_q8;  // foot_target_scaled_q's k
    uint8_t quarter;   // path_quarter of the last frame
};
// This frame's scale of a leg in phase ph whose side's scale is now target_q8 (taken as above).
int16_t steer_leg_q(LegSteerQ& s, PhaseQ ph, int16_t target_q8);
// leg_pose_scaled_q for the leg's phase already computed.
IkStatus leg_pose_at_q(const MotionPlanQ& m, FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geometry, uint8_t leg,
                       PhaseQ ph, int16_t scale_q8, int32_t& front_q16, int32_t& rear_q16);

// Back bend of the plan at cyc, Q16 rad.
inline int32_t back_pose_q(const MotionPlanQ& m, uint16_t cyc_q16) {
    return back_bend_q16(m.gait, m.back_amp_q16, cyc_q16);
}

}  // namespace gl
