// Builds the MJCF of the twin from TwinOptions: the geometry comes from the robot file
// (RobotConfig.leg), the rest from the physical numbers of docs/twin.md. The XML is generated
// rather than templated because the four legs, their closed-loop reference poses and their
// masses are all derived quantities. models/quadruped.xml is this output for the defaults
// (regenerate with `gaitlab-twin-model > models/quadruped.xml`; a test keeps it current).
//
// Names in the model (used by Twin and by anyone inspecting it):
//   bodies  front_half (root), rear_half, leg_<L>, crank_<L>_front|rear, distal_<L>_front|rear
//   joints  root (free), back, shaft_<L>, motor_<L>_front|rear, knee_<L>_front|rear
//   sites   led, foot_<L> (front distal tip = the foot), tip_<L>_rear (rear distal tip)
//   actuators servo0..servo8 in servo channel order (2i front motor of leg i, 2i+1 rear, 8 back)
// with <L> in leg order LH, LF, RH, RF.
#pragma once
#include <array>
#include <string>

#include "twin/five_bar_pose.h"
#include "twin/twin_options.h"

namespace gl::twin {

inline constexpr std::array<const char*, 4> kLegNames = {"LH", "LF", "RH", "RF"};

inline bool leg_is_front(int leg) { return leg == 1 || leg == 3; }
inline bool leg_is_left(int leg) { return leg == 0 || leg == 1; }

// The closed-loop pose the model is written in (its qpos0): every foot at the standing point
// (path.x_offset_mm, -path.stance_height_mm). Throws std::invalid_argument if unreachable.
FiveBarPose reference_leg_pose(const TwinOptions& o);

// Total mass of the generated robot in grams (payload included), for the docs and tests.
double robot_mass_g(const TwinOptions& o);

// The MJCF text. Throws std::invalid_argument naming the bad field on impossible options.
std::string build_mjcf(const TwinOptions& o);

}  // namespace gl::twin
