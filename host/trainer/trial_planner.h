// Trials planned for the arena: which way the coming trial goes (forward / backward along the
// robot's heading) and, when neither fits from where the robot stands, the start spot and
// heading it walks to first (a homing walk, trainer/homing.h).
//
// A trial's path is predicted from how its gait walked before (trainer/travel_model.h): the
// positions at every cycle of the trial, the stride scaled by score_margin (the repeats vary)
// and the end extended by slack_mm. It fits when every position stays inside the boundary
// guard's rectangle (the arena less its margin) less side_slack_mm, for the robot's heading and
// for the heading off by heading_sigma_rad (plus how much the gait's bends have varied) either
// way. A gait that has not walked yet (no travel model either way) is first walked for a couple
// of cycles from the arena's middle (a gait probe), so its first trial is planned like the
// others: a GA gait may walk sideways, curve, or go backwards under "forward".
//
// The start spot is found by placing the predicted path in the rectangle: its chord along
// the arena's long axis (or tilted up to max_tilt_rad towards the diagonal when the path is too
// long for the axis), centred across the arena, at the end that leaves the trial the room;
// of the candidates (either direction with a model, either end, each tilt), the one that fits
// with the least walking and turning.
#pragma once
#include <vector>
#include "trainer/boundary_guard.h"
#include "trainer/genes.h"
#include "trainer/travel_model.h"

namespace gl::trainer {

struct PlannerConfig {
    double slack_mm = 20;        // room kept beyond the predicted end of the trial
    double side_slack_mm = 5;    // ... and beside every predicted position, plus the sway
    double default_sway_mm = 6;  // the sway of a gait no trial has shown yet
    double zone_tol_x_mm = 25;   // a start spot: its centre +- these ...
    double zone_tol_y_mm = 20;
    double heading_tol_rad = 0.25;     // ... facing its heading within at most this
    double min_heading_tol_rad = 0.1;  // ... and at least this (what homing can reach)
    double heading_sigma_rad = 0.05;   // the error of a measured heading
    // How unsure a travel model is: from a gait probe only, of its start bend and its turn per
    // cycle; from one trial, of its bend (from more: how far their bends were apart); the turn
    // once a trial has shown it.
    double probe_bend_sigma_rad = 0.05, probe_turn_sigma_rad = 0.01;
    double trial_bend_sigma_rad = 0.03, trial_turn_sigma_rad = 0.005;
    double stride_factor = 1.0;  // a gait that has not walked: stride_factor * L per cycle
    double score_margin = 1.0;   // the predicted stride is this times the longest seen
    double max_tilt_rad = 0.45;  // the chord may tilt this far off the long axis
    int probe_cycles = 3;        // of a gait probe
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

// A place to walk to before a trial: centre, half-sizes, and the heading to face there
// (any_end: either end of the heading's axis will do).
struct HomingTarget {
    double x_mm = 0, y_mm = 0;
    double tol_x_mm = 0, tol_y_mm = 0;
    double heading_rad = 0;
    double heading_tol_rad = 0;
    bool any_end = true;
    bool contains(double x, double y) const;
};

// Length of the straight walk from (x, y) in direction angle before the LED would come within
// the guard's margin; a point inside the margin counts from the margin's nearest edge.
double room_mm(const BoundaryGuard& guard, double x_mm, double y_mm, double angle_rad);

// The travel model of a gait that has not walked: straight ahead, stride_factor * L per cycle.
TravelModel nominal_travel(const Genes& g, const PlannerConfig& cfg);

// Whether the predicted path of `model` from (x, y, heading) in direction stays inside the
// guard's rectangle less the side slack and the sway, with the end extended by the slack, for
// the heading and the turn and for both off by the heading's error and the model's uncertainty
// either way. free_mm (optional): the smallest distance left between a predicted position and
// the rectangle (negative: how far outside).
bool path_fits(const BoundaryGuard& guard, const TravelModel& model, double x_mm, double y_mm, double heading_rad,
               int direction, int cycles, const PlannerConfig& cfg, double* free_mm = nullptr);

struct TrialPlan {
    // probe: the heading is unknown (walk a little with the homing gait first). gait_probe: the
    // gait has not walked; target is the middle spot to walk it from. go: the trial fits in
    // `direction`. home: walk to target first; the trial then goes in `direction`.
    enum class Kind { go, probe, gait_probe, home };
    Kind kind = Kind::go;
    int direction = 1;
    HomingTarget target;
    bool fits = true;  // home: false when no start spot fits the whole path (the guard stops it)
};

// models[0]: forward, models[1]: backward (known = false: not walked yet).
TrialPlan plan_trial(const BoundaryGuard& guard, const RobotPose& pose, const TravelModel models[2], int cycles,
                     int preferred_direction, const PlannerConfig& cfg);

}  // namespace gl::trainer
