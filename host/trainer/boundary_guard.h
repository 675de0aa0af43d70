// The boundary guard of a trial: the LED came within `margin_mm` of the arena border, so the
// trial is stopped before the robot reaches the wall (end reason `boundary`). The arena is the
// rectangle [0, length] x [0, width] of the arena frame (vision/pose_stream.h). How a trial that
// the guard ended is scored: docs/spec-readings.md, "Trainer: trial protocol".
#pragma once
#include <algorithm>
#include <string>

namespace gl::trainer {

struct ArenaRect {
    double length_mm = 600;  // x
    double width_mm = 400;   // y
};

// Distance from (x, y) to the nearest side of the arena (negative outside it).
double border_distance_mm(const ArenaRect& a, double x_mm, double y_mm);
// Which side is nearest, for messages: "x = 0", "x = 600", "y = 0", "y = 400".
std::string nearest_side(const ArenaRect& a, double x_mm, double y_mm);

struct BoundaryGuard {
    bool enabled = false;
    ArenaRect arena;
    double margin_mm = 110;
    // A robot that starts within the margin (a homing walk may end a little inside it) may
    // come this much nearer to the border than where it started before the guard trips.
    double start_allowance_mm = 10;
    // True when a valid sample at (x, y) is within the margin; start_border_mm is the border
    // distance of the trial's first valid sample.
    bool tripped(double x_mm, double y_mm, double start_border_mm) const {
        if (!enabled) return false;
        const double limit = std::min(margin_mm, start_border_mm - start_allowance_mm);
        return border_distance_mm(arena, x_mm, y_mm) < limit;
    }
};

}  // namespace gl::trainer
