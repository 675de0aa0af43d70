// vision_cases_bench: the LED tracker (ArenaTracker, as `gaitlab track` runs it) on virtual
// camera sequences that sweep the LED's look and the scene: spot size (sigma 1-6 px), peak from
// dim to saturated, blooming, motion blur, tags inside the arena, a static reflection, a moving
// distractor and windows with the LED hidden. Per case it prints:
//   RMS / max  position error of the valid samples while the LED is visible (mm)
//   miss%      visible frames without a valid sample
//   hidden     frames reported valid while the LED is hidden
//   wrong      valid samples more than 5 mm from the truth; static: of those, on a static
//              feature (within 20 mm of a tag or the static reflection)
//   ms         tracker time per VGA frame (calibration frames not counted)
// Every sequence starts with the robot standing at the arena centre for 1.5 s (where a session
// starts), then walks a path that keeps 60 mm from the tags.
// Usage: vision_cases_bench [--case SUBSTRING] [--trace N]  (--trace: the tracker's figures for
// each of the first N frames)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "vision/arena_tracker.h"
#include "vision/virtual_camera.h"

using namespace gl::vision;
using clk = std::chrono::steady_clock;

namespace {

struct Case {
    std::string name;
    LedLook look;
    bool tags_inside = false;
    bool static_reflection = false;
    bool distractor = false;
    double speed_mm_s = 150;
    bool long_hide = false;
    bool twin_distractor = false;  // the distractor looks exactly like the LED
    int width = 640;               // the camera scaled to this width (the sim world: 320)
    unsigned random_look = 0;      // > 0: the sim world's look for this session seed
};

struct Result {
    double rms = 0, max = 0, miss_pct = 0, ms = 0;
    int visible = 0, missed = 0, hidden_valid = 0, wrong = 0, on_static = 0;
};

ArenaSpec arena_for(const Case& c) {
    ArenaSpec a = ArenaSpec::default_arena();
    if (c.tags_inside) {
        // Four tags inside the arena near its corners.
        const double m = 45;
        const double xy[4][2] = {{m, m}, {a.length_mm - m, m}, {a.length_mm - m, a.width_mm - m}, {m, a.width_mm - m}};
        for (size_t i = 0; i < a.tags.size() && i < 4; ++i) {
            a.tags[i].x_mm = xy[i][0];
            a.tags[i].y_mm = xy[i][1];
        }
    }
    return a;
}

const cv::Point2d kReflection{420, 130};

Result run_case(const Case& c, int trace_frames) {
    const ArenaSpec arena = arena_for(c);
    VirtualCameraConfig vc;
    vc.intrinsics = vc.intrinsics.scaled_to({c.width, c.width * 3 / 4});
    vc.set_led_look(c.random_look ? random_led_look(c.random_look, c.width) : c.look);
    vc.seed = 11;
    if (c.static_reflection) vc.extra_spots.push_back({false, kReflection.x, kReflection.y, 0, 2.0, 150});
    if (c.distractor) {
        // A hand-sized spot crossing the arena at 250 mm/s from t = 8 s to 11 s; it passes
        // within 60 mm of the LED's path.
        ExtraSpot d{false, -2000, 420, 30, 2.2 * c.look.sigma_px + 1, 0.7 * std::min(c.look.peak, 180.0)};
        if (c.twin_distractor) {
            d.sigma_px = c.look.sigma_px;
            d.peak = c.look.peak;
            d.z_mm = 50;
        }
        d.vx_mm_s = 250;
        d.vy_mm_s = -25;
        d.t_on_s = 8;
        d.t_off_s = 11;
        vc.extra_spots.push_back(d);
    }
    const double fps = 30, dur = c.long_hide ? 12 : 18, still = 1.5;
    if (c.long_hide) vc.led_hidden_s = {{5, 8}};
    else vc.led_hidden_s = {{5, 5.4}, {9.5, 9.9}, {14, 14.4}};
    VirtualCamera cam(arena, vc);
    ArenaTrackerConfig tc;
    tc.intrinsics = vc.intrinsics;
    ArenaTracker tr(arena, tc);
    tr.expect_led_at(300, 200);  // the session's start pose
    // A closed path around the centre, inside x 110..490, y 90..310, at the case's speed.
    const double ax = 190, ay = 110;
    const double w = c.speed_mm_s / (0.5 * (ax + ay) * 1.05);
    auto path = [&](double t) {
        if (t < still) return cv::Point2d(300, 200);
        double u = w * (t - still);
        return cv::Point2d(300 + ax * std::sin(u), 200 + ay * std::sin(2 * u) * 0.95);
    };
    std::vector<cv::Point2d> statics;
    for (const auto& tg : arena.tags) statics.emplace_back(tg.x_mm, tg.y_mm);
    if (c.static_reflection) statics.push_back(kReflection);
    Result r;
    double s2 = 0, track_ms = 0;
    int n_err = 0, timed = 0;
    for (int k = 0; k < int(dur * fps); ++k) {
        const double t = k / fps;
        const cv::Point2d p = path(t);
        RenderTruth truth;
        cv::Mat f = cam.render(p.x, p.y, t, &truth);
        const bool was_cal = tr.calibrated();
        auto t0 = clk::now();
        PoseSample s = tr.process(f, t);
        if (was_cal) {
            track_ms += std::chrono::duration<double, std::milli>(clk::now() - t0).count();
            ++timed;
        }
        if (!tr.calibrated()) continue;
        if (k < trace_frames) {
            const auto& o = tr.last_observation();
            const auto& md = tr.led_tracker().model();
            std::printf(
                "k %d vis %d valid %d reason %s state %s rej %d | blob c %.1f f %.0f a %d t %d sat %d hw %d ef %.2f | model c %.1f f %.0f a %.1f e %.1f hw %d n %d | truth %.1f %.1f | px %.2f %.2f\n",
                k, truth.led_visible, s.valid, to_string(s.reason), to_string(o.state), o.rejected, o.blob.contrast,
                o.blob.flux, o.blob.area_half_max, o.blob.area_tenth, o.blob.saturated, o.blob.half_window,
                o.blob.edge_fraction, md.contrast, md.flux, md.area, md.extent, md.half_window, md.still_frames,
                truth.led_px.x, truth.led_px.y, o.px.x, o.px.y);
        }
        if (truth.led_visible) {
            ++r.visible;
            if (!s.valid) ++r.missed;
        } else if (s.valid) {
            ++r.hidden_valid;
        }
        if (!s.valid) continue;
        const double e = std::hypot(s.x_mm - truth.led_x_mm, s.y_mm - truth.led_y_mm);
        if (truth.led_visible) {
            s2 += e * e;
            r.max = std::max(r.max, e);
            ++n_err;
        }
        if (e > 5 || !truth.led_visible) {
            if (trace_frames > 0) std::printf("wrong at k %d: error %.2f mm\n", k, e);
            ++r.wrong;
            for (const auto& q : statics)
                if (std::hypot(s.x_mm - q.x, s.y_mm - q.y) < 20) {
                    ++r.on_static;
                    break;
                }
        }
    }
    r.rms = std::sqrt(s2 / std::max(1, n_err));
    r.miss_pct = 100.0 * r.missed / std::max(1, r.visible);
    r.ms = track_ms / std::max(1, timed);
    return r;
}

std::vector<Case> cases() {
    std::vector<Case> v;
    v.push_back({"sigma 1.0 peak 170", led_look(1.0, 170)});
    v.push_back({"sigma 1.4 peak 170", led_look(1.4, 170)});
    v.push_back({"sigma 2.0 peak 170", led_look(2.0, 170)});
    v.push_back({"sigma 1.4 dim peak 45", led_look(1.4, 45)});
    v.push_back({"sigma 2.4 saturated 600", led_look(2.4, 600)});
    v.push_back({"sigma 4 saturated 600", led_look(4.0, 600)});
    v.push_back({"sigma 6 peak 150", led_look(6.0, 150)});
    v.push_back({"sigma 6 saturated 900", led_look(6.0, 900)});
    v.push_back({"sigma 2.4 sat + bloom 0.15", led_look(2.4, 600, 0.15)});
    v.push_back({"sigma 1.4 blur 400 mm/s 10 ms", led_look(1.4, 170, 0, 0.010), false, false, false, 400});
    v.push_back({"sigma 2.4 sat blur 400 mm/s", led_look(2.4, 600, 0.1, 0.010), false, false, false, 400});
    v.push_back({"tags inside, sigma 1.4", led_look(1.4, 170), true});
    v.push_back({"tags inside, sigma 2.4 sat", led_look(2.4, 600), true});
    v.push_back({"tags inside, sigma 4 sat", led_look(4.0, 600), true});
    v.push_back({"static reflection, sigma 2.4 sat", led_look(2.4, 600), true, true});
    v.push_back({"moving distractor, sigma 1.4", led_look(1.4, 170), false, false, true});
    v.push_back({"moving distractor, sigma 2.4 sat", led_look(2.4, 600), true, true, true});
    v.push_back({"hidden 3 s, tags inside + reflection", led_look(2.4, 600), true, true, false, 150, true});
    v.push_back({"LED-like distractor, sigma 1.4", led_look(1.4, 170), false, false, true, 150, false, true});
    v.push_back({"LED-like distractor, sigma 2.4 sat", led_look(2.4, 600), true, true, true, 150, false, true});
    v.push_back(
        {"LED-like distractor, blur 400 mm/s", led_look(1.4, 170, 0, 0.010), false, false, true, 400, false, true});
    for (unsigned seed = 1; seed <= 8; ++seed) {
        Case c{"sim world look, seed " + std::to_string(seed) + ", 320x240", {}, false, false, false, 150};
        c.width = 320;
        c.random_look = seed;
        v.push_back(c);
    }
    return v;
}

}  // namespace

int main(int argc, char** argv) {
    std::string only;
    int trace = 0;
    for (int i = 1; i + 1 < argc; ++i) {
        if (!std::strcmp(argv[i], "--case")) only = argv[i + 1];
        if (!std::strcmp(argv[i], "--trace")) trace = std::atoi(argv[i + 1]);
    }
    std::printf(
        "vision_cases_bench: ArenaTracker on the virtual camera, 640x480, f=800 px, k1=-0.12, noise sigma 2, LED "
        "50 mm high, 30 fps, LED hidden 3 x 12 frames (or 3 s)\n");
    std::printf("%-44s %8s %8s %7s %7s %6s %6s %7s\n", "case", "RMS mm", "max mm", "miss%", "hidden", "wrong", "static",
                "ms");
    for (const auto& c : cases()) {
        if (!only.empty() && c.name.find(only) == std::string::npos) continue;
        Result r = run_case(c, trace);
        std::string name = c.name;
        if (c.random_look) {
            const LedLook l = random_led_look(c.random_look, c.width);
            char buf[96];
            std::snprintf(buf, sizeof buf, " (s %.2f p %.0f b %.2f e %.0f ms)", l.sigma_px, l.peak, l.bloom_fraction,
                          l.exposure_s * 1000);
            name = "sim look " + std::to_string(c.random_look) + buf;
        }
        std::printf("%-44s %8.3f %8.3f %7.2f %7d %6d %6d %7.3f\n", name.c_str(), r.rms, r.max, r.miss_pct,
                    r.hidden_valid, r.wrong, r.on_static, r.ms);
        std::fflush(stdout);
    }
    return 0;
}
