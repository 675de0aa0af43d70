// Trials planned for the arena: which way the coming trial goes (forward / backward along the
// robot's heading) and, when neither fits from where the robot stands, the start zone it walks
// to first (a homing walk, trainer/homing.h). The trial's expected path is a straight line of
// the expected distance along the heading; it fits when that line stays inside the boundary
// guard's rectangle (the arena less its margin). Start zones lie on the arena's long axis
// (y = width / 2), one near each short side, with the robot facing along x: from the zone at
// the x = 0 end a trial towards +x has the arena's full usable length, and the same from the
// other end towards -x.
#pragma once
#include <vector>
#include "trainer/boundary_guard.h"
#include "trainer/genes.h"

namespace gl::trainer {

struct PlannerConfig {
    double slack_mm = 30;       // room kept beyond the expected distance
    double zone_tol_x_mm = 25;  // a start zone: its centre +- these ...
    double zone_tol_y_mm = 40;
    double heading_tol_rad = 0.3;  // ... facing along x within this
    double stride_factor = 1.0;    // expected distance per cycle = stride_factor * L (no scores yet)
    double score_margin = 1.15;    // expected distance = this * the gait's longest scored d
    // Whether the robot can turn (steering). Without it a robot can only slide along the line
    // of its heading: the start spot is then on that line, at the end that leaves the trial
    // the most room.
    bool can_steer = true;
};

// Where the robot is; heading is the direction in which it walks forward (arena frame, rad).
struct RobotPose {
    double x_mm = 0, y_mm = 0;
    bool heading_known = false;
    double heading_rad = 0;
};

// A place to walk to before a trial: centre, half-sizes, and the heading to face there.
struct HomingTarget {
    double x_mm = 0, y_mm = 0;
    double tol_x_mm = 0, tol_y_mm = 0;
    double heading_rad = 0;
    double heading_tol_rad = 0;
    bool contains(double x, double y) const;
};

// Length of the straight walk from (x, y) in direction angle before the LED would come within
// the guard's margin; a point inside the margin counts from the margin's nearest edge.
double room_mm(const BoundaryGuard& guard, double x_mm, double y_mm, double angle_rad);

// The distance a trial of this gait is expected to walk: from its scored repeats (their
// longest net displacement d, times score_margin) when there are any, else cycles * L *
// stride_factor.
double expected_distance_mm(const Genes& g, int cycles, const std::vector<double>& scored_d_mm,
                            const PlannerConfig& cfg);

struct TrialPlan {
    enum class Kind { go, probe, home };
    Kind kind = Kind::go;
    int direction = 1;    // go: the trial's direction; home: the trial's direction once there
    HomingTarget target;  // home: where to walk first
    double need_mm = 0;   // expected distance + slack
    double room_forward_mm = 0, room_backward_mm = 0;  // from where the robot is (heading known)
};

// How a gait's trials bend: the angle from the robot's heading (backward: its reverse) to the
// chord of the walked path, per direction, as measured on its earlier trials (a gait that curves
// left by 40 degrees over a trial has a chord ~20 degrees left of the start heading).
struct PathBend {
    double forward_rad = 0, backward_rad = 0;
};

// probe: the heading is unknown (walk a little first to see it). go: the trial fits in the
// preferred direction (else in the other). home: it fits in neither; the target is the start
// zone, of the two, nearer the robot (without steering: the spot on the heading's line), and
// direction the trial it serves.
// The room of each direction is measured along its chord (heading + bend); the zone's heading
// is set so that the chord of the trial it serves runs along x.
TrialPlan plan_trial(const BoundaryGuard& guard, const RobotPose& pose, double expected_mm, int preferred_direction,
                     const PlannerConfig& cfg, const PathBend& bend = {});

}  // namespace gl::trainer
