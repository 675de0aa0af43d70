// vision_bench: figures of the vision pipeline on virtual camera sequences with ground truth.
//  - position error (RMS, max) in mm over a grid covering the whole arena, with lens distortion
//    and the LED 50 mm above the floor, calibrated from the tags as `gaitlab track` does;
//    also without the parallax correction, to show what it buys;
//  - LED tracker time per VGA frame (ROI tracking, and full-frame re-acquisition);
//  - AprilTag detection time per VGA frame.
// Usage: vision_bench [--frames N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "vision/arena_tracker.h"
#include "vision/tag_detector.h"
#include "vision/virtual_camera.h"

using namespace gl::vision;
using clk = std::chrono::steady_clock;

static double ms_since(clk::time_point t0) {
    return std::chrono::duration<double, std::milli>(clk::now() - t0).count();
}

struct ErrorStats {
    double rms = 0, max = 0;
    int n = 0, invalid = 0;
};

// Calibrate from the first frames, then visit a grid over the whole arena (the LED still for a
// few frames at each node, as when the robot stands at the start pose).
static ErrorStats position_errors(const VirtualCameraConfig& vc, bool with_intrinsics, bool parallax) {
    ArenaSpec arena = ArenaSpec::default_arena();
    VirtualCamera cam(arena, vc);
    ArenaTrackerConfig cfg;
    if (with_intrinsics) cfg.intrinsics = vc.intrinsics;
    ArenaTracker tr(arena, cfg);
    double t = 0;
    // Calibration frames with the robot standing at the serpentine's start.
    for (int i = 0; i < cfg.calibration_frames; ++i, t += 1 / 30.0) tr.process(cam.render(10, 10, t), t);
    ErrorStats e;
    double s2 = 0;
    // A serpentine over the whole arena (10 mm from the edges) at 150 mm/s, one sample a frame.
    std::vector<cv::Point2d> way;
    int row = 0;
    for (double y = 10; y <= arena.width_mm - 10 + 1e-9; y += 38, ++row) {
        way.emplace_back(row % 2 ? arena.length_mm - 10 : 10, y);
        way.emplace_back(row % 2 ? 10 : arena.length_mm - 10, y);
    }
    const double v = 150, dt = 1 / 30.0;
    double s_along = 0;
    for (size_t seg = 0; seg + 1 < way.size();) {
        double len = cv::norm(way[seg + 1] - way[seg]);
        if (s_along > len) {
            s_along -= len;
            ++seg;
            continue;
        }
        cv::Point2d p0 = way[seg] + (way[seg + 1] - way[seg]) * (s_along / len);
        s_along += v * dt;
        t += dt;
        RenderTruth truth;
        cv::Mat f = cam.render(p0.x, p0.y, t, &truth);
        PoseSample s = tr.process(f, t);
        if (!s.valid) {
            ++e.invalid;
            continue;
        }
        cv::Point2d p(s.x_mm, s.y_mm);
        if (!parallax) p = tr.calibration().floor_point(tr.last_observation().px);
        double d = std::hypot(p.x - truth.led_x_mm, p.y - truth.led_y_mm);
        s2 += d * d;
        e.max = std::max(e.max, d);
        ++e.n;
    }
    e.rms = std::sqrt(s2 / std::max(1, e.n));
    return e;
}

int main(int argc, char** argv) {
    int frames = 600;
    for (int i = 1; i + 1 < argc; ++i)
        if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[i + 1]);

    std::printf(
        "vision_bench: virtual camera 640x480, f=800 px, k1=-0.12, camera 1000 mm from the arena centre, "
        "tilt 4 deg, LED 50 mm high, noise sigma 2\n");
    VirtualCameraConfig vc;
    struct Case {
        const char* name;
        bool intr, parallax;
    } cases[] = {{"intrinsics file + parallax correction", true, true},
                 {"intrinsics file, NO parallax correction", true, false},
                 {"no intrinsics (f from tags) + parallax", false, true}};
    for (const auto& c : cases) {
        auto t0 = clk::now();
        ErrorStats e = position_errors(vc, c.intr, c.parallax);
        std::printf("position error [%s]: RMS %.3f mm, max %.3f mm over %d frames (%d invalid)  [%.0f ms]\n", c.name,
                    e.rms, e.max, e.n, e.invalid, ms_since(t0));
    }
    VirtualCameraConfig vc2 = vc;
    vc2.tilt_deg = 12;
    vc2.intrinsics.dist.at<double>(0) = -0.25;
    ErrorStats e2 = position_errors(vc2, true, true);
    std::printf("position error [tilt 12 deg, k1=-0.25]: RMS %.3f mm, max %.3f mm over %d frames\n", e2.rms, e2.max,
                e2.n);

    // Tracker timing on a moving LED (frames rendered beforehand, not timed).
    ArenaSpec arena = ArenaSpec::default_arena();
    VirtualCamera cam(arena, vc);
    std::vector<cv::Mat> seq;
    for (int k = 0; k < std::min(frames, 300); ++k) {
        double t = k / 30.0;
        seq.push_back(cam.render(300 + 250 * std::sin(t * 0.9), 200 + 150 * std::sin(t * 1.7), t));
    }
    LedTracker trk;
    trk.update(seq[0], 0);
    auto t0 = clk::now();
    int n = 0, valid = 0;
    for (int rep = 0; n < frames; ++rep)
        for (size_t k = 0; k < seq.size() && n < frames; ++k, ++n) {
            // Time runs on across repetitions; the jump back to the start is a fresh search.
            if (k == 0) trk.reset();
            valid += trk.update(seq[k], (rep * seq.size() + k) / 30.0).valid;
        }
    double ms_track = ms_since(t0) / n;
    std::printf("LED tracker, ROI tracking: %.4f ms per VGA frame (%d frames, %d valid)\n", ms_track, n, valid);
    t0 = clk::now();
    for (int k = 0; k < 100; ++k) {
        trk.reset();
        trk.update(seq[size_t(k) % seq.size()], 0);
    }
    std::printf("LED tracker, full-frame acquisition: %.4f ms per VGA frame\n", ms_since(t0) / 100);

    TagDetector det;
    auto tags = det.detect(seq[0]);
    t0 = clk::now();
    const int nt = 30;
    for (int k = 0; k < nt; ++k) det.detect(seq[size_t(k) % seq.size()]);
    std::printf("AprilTag detection (tag36h11, decimate 1, 1 thread): %.2f ms per VGA frame, %zu tags found\n",
                ms_since(t0) / nt, tags.size());
    TagDetectorConfig fast;
    fast.quad_decimate = 2;
    TagDetector det2(fast);
    auto tags2 = det2.detect(seq[0]);
    t0 = clk::now();
    for (int k = 0; k < nt; ++k) det2.detect(seq[size_t(k) % seq.size()]);
    std::printf("AprilTag detection (decimate 2): %.2f ms per VGA frame, %zu tags found\n", ms_since(t0) / nt,
                tags2.size());
    t0 = clk::now();
    for (int k = 0; k < 30; ++k) cam.render(300, 200, k / 30.0);
    std::printf("virtual camera render: %.2f ms per VGA frame\n", ms_since(t0) / 30);
    return 0;
}
