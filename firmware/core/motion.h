// The whole robot's joint angles: scheduler + foot path + IK for the four legs, plus the back.
#pragma once
#include <stdint.h>
#include "core/five_bar_ik.h"
#include "core/foot_path.h"
#include "core/hal.h"
#include "core/types.h"

namespace gl {

// Joint angles (radians) of the gait at time t: angles_rad[2i] = front motor and [2i+1] = rear
// motor of leg i (SPEC 1 order), [8] = back bend. Returns ok, or the first leg's IK failure; a
// failing leg's two angles are left untouched (the caller keeps its previous pose there) while
// the other legs and the back are still written.
IkStatus gait_pose(const Gait& g, const RobotConfig& cfg, float t_ms, int8_t direction,
                   float angles_rad[hal::kServoCount]);

// Joint angles for explicit foot targets (e.g. a start pose or a host-commanded posture), same
// layout and failure rule as gait_pose.
IkStatus foot_pose(const RobotConfig& cfg, const FootTarget feet[kLegCount], float back_rad,
                   float angles_rad[hal::kServoCount]);

}  // namespace gl
