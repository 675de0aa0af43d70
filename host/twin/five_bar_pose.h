// Closed-loop configurations of the physical five-bar leg, in double precision, for building
// and placing the MuJoCo model (reference pose of the loop, start pose of a trial). The twin
// does not borrow the firmware's IK for this: the physics must stay an independent check of it.
// Same frame and branch as spec §2: leg frame x forward, y up, motors at (+-s/2, 0); knees
// outside; foot below the elbows.
#pragma once
#include <optional>

#include "core/types.h"

namespace gl::twin {

struct FiveBarPose {
    double theta_front, theta_rear;  // crank angles (rad, from +x counter-clockwise)
    double phi_front, phi_rear;      // distal link angles (rad), elbow -> foot
    double foot_x_mm, foot_y_mm;
};

// Foot target -> full pose; nullopt if the target is out of reach of either chain.
std::optional<FiveBarPose> five_bar_pose_from_foot(const FiveBarGeometry& g, double x_mm, double y_mm);

// Motor angles -> full pose; nullopt if the two elbows are too far apart (or coincide).
std::optional<FiveBarPose> five_bar_pose_from_motors(const FiveBarGeometry& g, double theta_front, double theta_rear);

}  // namespace gl::twin
