// spec §1 defaults for the robot description, used until a robot file overrides them.
#pragma once
#include "core/firmware_config.h"
#include "core/types.h"

namespace gl {

// Geometry 35/42/68 mm with a 5 deg singularity margin; stance 80 mm below the axes, swing
// 15 mm, stride centred (x offset 0); back amplitude 20 deg; slew limit 600 deg/s (MG90S
// ~0.1 s / 60 deg); robot id 1. Every servo: centre 1500 us, direction +1, 2000 us per 180 deg
// (636.62 us/rad), limits [600, 2400] us. Each leg servo's zero angle is its joint angle at the
// nominal standing foot (x_offset, -stance_height), so the centre pulse is the standing pose;
// the back servo's zero is 0 rad (flat back).
RobotConfig default_robot_config();
// The same, written in place (the firmware's boot: no RobotConfig temporary on the stack).
void default_robot_config(RobotConfig& cfg);

// The same defaults as the firmware holds them (wire units: 0.01 mm, 0.01 deg, 0.1 us/rad), from
// constants in flash: each leg servo's zero is the standing pose's joint angle rounded to
// 0.01 deg (-46.34 deg front, -133.66 deg rear; tests check them against the IK), the scale
// 636.6 us/rad.
void default_firmware_config(FirmwareConfig& cfg);

// Re-derives every leg servo's zero_angle_rad from cfg.leg and cfg.path (the standing pose
// = centre pulse convention above). False, cfg untouched, if the standing foot is unreachable.
bool set_standing_zero_angles(RobotConfig& cfg);

}  // namespace gl
