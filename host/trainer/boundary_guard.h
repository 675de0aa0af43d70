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

// Where the LED may go during a trial: the rectangle [x_lo, x_hi] x [y_lo, y_hi].
struct GuardLimits {
    double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
    bool contains(double x_mm, double y_mm) const {
        return x_mm >= x_lo && x_mm <= x_hi && y_mm >= y_lo && y_mm <= y_hi;
    }
    // Distance from (x, y) to the nearest side of the rectangle (negative outside it).
    double inside_mm(double x_mm, double y_mm) const {
        return std::min({x_mm - x_lo, x_hi - x_mm, y_mm - y_lo, y_hi - y_mm});
    }
};

struct BoundaryGuard {
    bool enabled = false;
    ArenaRect arena;
    double margin_mm = 110;
    // A robot that starts within the margin of a side (a homing walk may end a little inside
    // it) may come this much nearer to that side than where it started before the guard trips;
    // the other sides keep the whole margin.
    double start_allowance_mm = 10;
    // The limits of a trial whose first valid sample is (x0, y0).
    GuardLimits limits(double x0_mm, double y0_mm) const {
        auto keep = [&](double start_dist) { return std::min(margin_mm, start_dist - start_allowance_mm); };
        GuardLimits g;
        g.x_lo = keep(x0_mm);
        g.x_hi = arena.length_mm - keep(arena.length_mm - x0_mm);
        g.y_lo = keep(y0_mm);
        g.y_hi = arena.width_mm - keep(arena.width_mm - y0_mm);
        return g;
    }
    // True when a valid sample at (x, y) is outside the trial's limits.
    bool tripped(double x_mm, double y_mm, const GuardLimits& g) const { return enabled && !g.contains(x_mm, y_mm); }
};

}  // namespace gl::trainer
