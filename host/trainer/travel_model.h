// How a gait carries the robot in one direction (forward or backward), learned from its own
// walks, so the arena keeper can plan where a trial starts (trainer/trial_planner.h).
//
// The path is an arc sampled once per gait cycle: in cycle k (0, 1, ...) the robot moves
// stride_mm along the angle  travel + start_bend + turn * (k + 1/2),  where travel is the
// robot's heading (forward) or the heading + pi (backward), start_bend is where the gait's
// path really leaves (a GA gait may walk sideways, or backwards under "forward": pi), and turn
// is how much the robot's heading changes per cycle (+: counter-clockwise). Positions one cycle
// apart are at the same phase of the gait, so the body's sway inside a cycle cancels out.
//
// Learned from the gait's trials (the track and the heading the trial started with) and from a
// short probe walk of the gait before its first trial (two cycles: the chord gives the bend and
// the stride; its turn is taken as 0, since a heading change over two cycles, measured by a
// walk of the homing gait, is too noisy to extrapolate over a trial).
#pragma once
#include <vector>
#include "trainer/track.h"

namespace gl::trainer {

struct TravelModel {
    bool known = false;
    double start_bend_rad = 0;
    double turn_rad_per_cycle = 0;
    double stride_mm = 0;  // per cycle: the longest seen (room is planned for the fastest repeat)
    // How far apart the measured start bends were (rad): 0 from one measurement. The planner
    // adds it to its heading tolerance.
    double bend_spread_rad = 0;
    // How far the LED strays from the per-cycle path inside a cycle (the body's sway): the
    // largest seen on a trial's track; negative until a track has shown it.
    double sway_mm = -1;
    int walks = 0;            // measurements merged
    bool from_trial = false;  // at least one was a whole trial (a probe's is then dropped)

    // Merges one measurement (circular mean of the bends and mean turn, the longest stride and
    // sway; sway_mm < 0: not measured). The first trial's measurement replaces what a gait
    // probe said: two cycles from standing say less than a trial.
    void add(double start_bend_rad, double turn_rad_per_cycle, double stride_mm, double sway_mm = -1,
             bool trial = true);
};

// One walk's measurement: positions at whole cycles and what they say.
struct TravelMeasurement {
    bool ok = false;             // false: the walk was too short or too small to say anything
    double start_angle_rad = 0;  // arena frame, direction of the path at its start
    double turn_rad_per_cycle = 0;
    double stride_mm = 0;
    double sway_mm = -1;  // largest distance of a sample from the per-cycle path (< 0: not measured)
    int cycles = 0;       // whole cycles measured
};

// From a track (valid samples; t_s from the first sample = the start of the walk) and the
// gait's period: the positions at t = 0, T, 2T, ... (nearest sample within a quarter of T),
// a line fitted to the angles of the steps between them (turn = its slope). A walk of less
// than one cycle gives the chord's angle when it moved at least min_chord_mm.
TravelMeasurement measure_travel(const Track& track, double period_s, double min_chord_mm = 20);

// The predicted positions (x, y) after 0, 1, ..., cycles cycles from (x, y) with heading, in
// direction (+1 / -1).
struct PathPoint {
    double x_mm, y_mm;
};
std::vector<PathPoint> predict_path(const TravelModel& m, double x_mm, double y_mm, double heading_rad, int direction,
                                    int cycles);

}  // namespace gl::trainer
