// Lpath of spec §5 without the tracking noise. Raw frame-to-frame sums grow with jitter (0.5 mm
// at 30 fps adds ~100 mm over 7 s), so the path is first de-noised in two steps:
//  1. a running median (kills single-frame outliers) then a centred moving average (shrinks the
//     remaining jitter), both with windows that shrink symmetrically at the ends so the end
//     points are not dragged inwards;
//  2. distance-threshold resampling with hysteresis: a new vertex is taken only once the path
//     has moved at least `step_mm` away from the previous vertex. A standing, jittering robot
//     never leaves the first vertex; a real path is followed by chords of about step_mm, which
//     on a curve of radius R cut only ~step^2/(24 R^2) of its length.
// The resampled polyline starts and ends at the smoothed end points, so Lpath >= d always.
#pragma once
#include <vector>

namespace gl::trainer {

struct Point2 {
    double x = 0, y = 0;
};

struct PathSmoothing {
    int median_window = 5;  // odd, samples
    int smooth_window = 5;  // odd, samples
    double step_mm = 4;     // resampling hysteresis
};

std::vector<Point2> smooth_path(const std::vector<Point2>& raw, const PathSmoothing& p);
// Length of the resampled polyline of an already smoothed path.
double resampled_length(const std::vector<Point2>& smoothed, double step_mm);
// Raw frame-to-frame length (for comparison and diagnostics).
double raw_length(const std::vector<Point2>& pts);

}  // namespace gl::trainer
