// The LED tracker on real-looking footage: the LED's look learned from the frames (sigma 1-6 px,
// dim, saturated, blooming), nothing static ever reported as the LED, a reason on every invalid
// sample, motion blur and a moving distractor.
#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <fstream>
#include <functional>
#include <memory>
#include <string>

#include "vision/arena_tracker.h"
#include "vision/capture_pose_stream.h"
#include "vision/tag_detector.h"
#include "vision/track_writer.h"
#include "vision/virtual_camera.h"

using namespace gl::vision;

namespace {

// The default arena with its four tags moved inside, near the corners.
ArenaSpec tags_inside() {
    ArenaSpec a = ArenaSpec::default_arena();
    const double xy[4][2] = {{45, 45}, {555, 45}, {555, 355}, {45, 355}};
    for (size_t i = 0; i < 4; ++i) {
        a.tags[i].x_mm = xy[i][0];
        a.tags[i].y_mm = xy[i][1];
    }
    return a;
}

// A tracker calibrated from one noiseless frame of the scene (as calibrate-arena does), told
// where the robot stands at the start.
std::unique_ptr<ArenaTracker> calibrated_tracker(const ArenaSpec& arena, const VirtualCameraConfig& vc,
                                                 cv::Point2d start) {
    VirtualCameraConfig clean = vc;
    clean.noise_sigma = 0;
    VirtualCamera cam(arena, clean);
    TagDetector det;
    ArenaCalibration cal = calibrate_arena(det.detect(cam.render(start.x, start.y, 0)), arena, vc.intrinsics);
    auto tr = std::make_unique<ArenaTracker>(arena);
    tr->set_calibration(cal);
    tr->expect_led_at(start.x, start.y);
    return tr;
}

struct Run {
    double rms = 0, max = 0;
    int visible = 0, missed = 0, hidden_valid = 0, far_valid = 0;
    std::vector<PoseSample> samples;
};

// Standing at `start` for still_s, then along `path`; errors of the valid samples while the
// LED is visible, misses, and valid samples while it is hidden or far (> 5 mm) from the truth.
Run run(ArenaTracker& tr, VirtualCamera& cam, const std::function<cv::Point2d(double)>& path, double duration_s) {
    Run r;
    double s2 = 0;
    int n = 0;
    for (int k = 0; k < int(duration_s * 30); ++k) {
        const double t = k / 30.0;
        const cv::Point2d p = path(t);
        RenderTruth truth;
        PoseSample s = tr.process(cam.render(p.x, p.y, t, &truth), t);
        r.samples.push_back(s);
        if (truth.led_visible) {
            ++r.visible;
            r.missed += !s.valid;
        } else if (s.valid) {
            ++r.hidden_valid;
        }
        if (!s.valid) continue;
        const double e = std::hypot(s.x_mm - truth.led_x_mm, s.y_mm - truth.led_y_mm);
        if (e > 5) ++r.far_valid;
        if (truth.led_visible) {
            s2 += e * e;
            r.max = std::max(r.max, e);
            ++n;
        }
    }
    r.rms = std::sqrt(s2 / std::max(1, n));
    return r;
}

// Still at the centre for 1 s, then a loop through the arena at about 150 mm/s.
cv::Point2d loop_path(double t) {
    if (t < 1) return {300, 200};
    const double u = 0.9 * (t - 1);
    return {300 + 180 * std::sin(u), 200 + 100 * std::sin(2 * u)};
}

}  // namespace

TEST_CASE("spots from sigma 1 to 6 px, dim, saturated or blooming track within 0.5 mm RMS") {
    const ArenaSpec arena = tags_inside();
    struct Look {
        const char* name;
        LedLook look;
    } looks[] = {{"sigma 1", led_look(1.0, 170)},
                 {"sigma 1.4 dim", led_look(1.4, 45)},
                 {"sigma 2.4 saturated", led_look(2.4, 600)},
                 {"sigma 4 saturated", led_look(4.0, 600)},
                 {"sigma 6", led_look(6.0, 150)},
                 {"sigma 6 saturated", led_look(6.0, 900)},
                 {"sigma 2.4 blooming", led_look(2.4, 600, 0.15)}};
    for (const auto& l : looks) {
        INFO(l.name);
        VirtualCameraConfig vc;
        vc.set_led_look(l.look);
        VirtualCamera cam(arena, vc);
        auto tr = calibrated_tracker(arena, vc, {300, 200});
        Run r = run(*tr, cam, loop_path, 6);
        CHECK(r.rms < 0.5);
        CHECK(r.max < 2.0);
        CHECK(r.missed <= r.visible / 50);
        CHECK(r.far_valid == 0);
        // The model was learned from the still frames and describes this spot.
        const LedModel& m = tr->led_tracker().model();
        CHECK(m.still_frames == tr->led_tracker().config().learn_frames);
        CHECK((m.saturated > 1) == (l.look.peak > 300));
        if (l.look.sigma_px >= 4) CHECK(m.extent > 100);
        if (l.look.sigma_px <= 1.4) CHECK(m.extent < 60);
    }
}

TEST_CASE("the model adapts to an LED that dims slowly during the session") {
    const ArenaSpec arena = ArenaSpec::default_arena();
    VirtualCameraConfig vc;
    vc.set_led_look(led_look(1.6, 200));
    auto tr = calibrated_tracker(arena, vc, {300, 200});
    int missed = 0;
    double first_contrast = 0;
    // The battery sags: the LED loses 60 % of its light over 40 s, in steps of 1.5 % a second
    // (a camera per step: building one renders the arena's background).
    std::optional<VirtualCamera> cam;
    for (int k = 0; k < 1200; ++k) {
        const double t = k / 30.0;
        if (k % 30 == 0) {
            vc.led_peak = 200 * (1 - 0.6 * t / 40);
            cam.emplace(arena, vc);
        }
        const cv::Point2d p = loop_path(t);
        missed += !tr->process(cam->render(p.x, p.y, t), t).valid;
        if (k == 40) first_contrast = tr->led_tracker().model().contrast;
    }
    CHECK(missed == 0);
    // Beyond the contrast tolerance of the first model, yet followed.
    CHECK(tr->led_tracker().model().contrast < 0.5 * first_contrast);
}

TEST_CASE("tags inside the arena and a static reflection are never the LED, even while it is hidden") {
    const ArenaSpec arena = tags_inside();
    VirtualCameraConfig vc;
    vc.set_led_look(led_look(2.4, 600));
    // A glint as bright as the LED and of its size, on the floor where the robot passes.
    vc.extra_spots.push_back({false, 420, 130, 0, 2.4, 600});
    vc.led_hidden_s = {{3, 6}};
    VirtualCamera cam(arena, vc);
    auto tr = calibrated_tracker(arena, vc, {300, 200});
    Run r = run(*tr, cam, loop_path, 8);
    CHECK(r.hidden_valid == 0);
    CHECK(r.far_valid == 0);
    CHECK(r.missed <= r.visible / 50);
    CHECK(r.rms < 0.5);
    // While hidden: occluded for the coast frames, then not found or rejected as static.
    const auto& hidden = r.samples[size_t(3.2 * 30)];
    CHECK_FALSE(hidden.valid);
    CHECK((hidden.reason == SampleReason::not_found || hidden.reason == SampleReason::rejected_static));
    CHECK(r.samples[size_t(3 * 30)].reason == SampleReason::occluded);
}

TEST_CASE("the first lock is the LED at the robot's start, not a brighter static spot") {
    const ArenaSpec arena = ArenaSpec::default_arena();
    VirtualCameraConfig vc;
    vc.set_led_look(led_look(1.4, 120));
    vc.extra_spots.push_back({false, 450, 300, 50, 1.6, 180});  // a brighter lamp glint
    VirtualCamera cam(arena, vc);
    auto tr = calibrated_tracker(arena, vc, {300, 200});
    Run r = run(*tr, cam, loop_path, 4);
    CHECK(r.far_valid == 0);
    CHECK(r.missed == 0);
}

TEST_CASE("an invalid sample says why: occluded, then not found, and ambiguous beside a twin spot") {
    const ArenaSpec arena = ArenaSpec::default_arena();
    VirtualCameraConfig vc;
    vc.led_hidden_s = {{1.5, 2.5}};
    // From 3 s on, an LED-like spot 6 mm from the LED: no way to tell them apart.
    ExtraSpot twin{true, 6, 0, 50, 1.4, 170};
    twin.t_on_s = 3;
    vc.extra_spots.push_back(twin);
    VirtualCamera cam(arena, vc);
    auto tr = calibrated_tracker(arena, vc, {300, 200});
    Run r = run(*tr, cam, loop_path, 3.5);
    const auto reason = [&](double t) { return r.samples[size_t(std::lround(t * 30))].reason; };
    CHECK(r.samples[40].valid);
    CHECK(reason(1.5) == SampleReason::occluded);
    CHECK(reason(2.3) == SampleReason::not_found);
    CHECK(r.samples[size_t(2.8 * 30)].valid);
    for (int k = int(3.05 * 30); k < int(3.5 * 30); ++k) {
        INFO("frame ", k);
        CHECK_FALSE(r.samples[size_t(k)].valid);
        CHECK(r.samples[size_t(k)].reason == SampleReason::ambiguous);
    }
}

TEST_CASE("frames the camera dropped come out as camera_gap samples") {
    const ArenaSpec arena = ArenaSpec::default_arena();
    SimSettings sim;
    sim.duration_s = 4;
    sim.frame_drop_probability = 0.1;
    sim.jitter_s = 0;
    CapturePoseStream ps(std::make_unique<SimFrameSource>(arena, sim), arena);
    PoseSample s;
    int gaps = 0, valid = 0, n = 0;
    double last_t = -1;
    while (ps.next(s, 5.0)) {
        CHECK(s.t_s > last_t);
        last_t = s.t_s;
        ++n;
        if (s.reason == SampleReason::camera_gap) {
            CHECK_FALSE(s.valid);
            ++gaps;
        }
        valid += s.valid;
    }
    // One sample per frame slot after calibration: about 10 % of them gaps.
    CHECK(n > 100);
    CHECK(gaps > n / 20);
    CHECK(gaps < n / 5);
    CHECK(valid + gaps >= n - 2);
}

TEST_CASE("the track CSV carries the reason of every invalid row") {
    const std::string path = std::string(GAITLAB_BINARY_DIR) + "/test_led_look_track.csv";
    {
        TrackWriter w(path);
        PoseSample a;
        a.t_s = 0.5;
        a.x_mm = 10;
        a.y_mm = 20;
        a.valid = true;
        a.reason = SampleReason::ok;
        w.write(a);
        PoseSample b;
        b.t_s = 0.6;
        b.reason = SampleReason::rejected_static;
        w.write(b);
        w.close();
    }
    std::ifstream in(path);
    std::string header, row1, row2;
    std::getline(in, header);
    std::getline(in, row1);
    std::getline(in, row2);
    CHECK(header == "t_s,x_mm,y_mm,valid,reason");
    CHECK(row1 == "0.500000,10.000,20.000,1,ok");
    CHECK(row2 == "0.600000,,,0,rejected_static");
    SampleReason r;
    CHECK(parse_sample_reason("camera_gap", r));
    CHECK(r == SampleReason::camera_gap);
    CHECK_FALSE(parse_sample_reason("lost", r));
}

TEST_CASE("the sim world's per-session LED looks differ by seed and all track at 320x240") {
    const LedLook a = random_led_look(1, 640), b = random_led_look(1, 640), c = random_led_look(2, 640);
    CHECK(a.sigma_px == b.sigma_px);
    CHECK(a.peak == b.peak);
    CHECK(a.sigma_px != c.sigma_px);
    CHECK(random_led_look(1, 320).sigma_px == doctest::Approx(a.sigma_px / 2));
    int saturated = 0;
    for (unsigned seed = 1; seed <= 40; ++seed) {
        const LedLook l = random_led_look(seed, 640);
        CHECK(l.sigma_px >= 1.0);
        CHECK(l.sigma_px <= 3.0);
        CHECK(l.peak >= 80);
        CHECK(l.peak <= 600);
        CHECK(l.exposure_s <= 0.010);
        saturated += l.peak > 190;
    }
    CHECK(saturated > 5);
    CHECK(saturated < 35);
    const ArenaSpec arena = ArenaSpec::default_arena();
    for (unsigned seed = 1; seed <= 4; ++seed) {
        INFO("seed ", seed);
        VirtualCameraConfig vc;
        vc.intrinsics = vc.intrinsics.scaled_to({320, 240});
        vc.set_led_look(random_led_look(seed, 320));
        VirtualCamera cam(arena, vc);
        auto tr = calibrated_tracker(arena, vc, {300, 200});
        Run r = run(*tr, cam, loop_path, 5);
        CHECK(r.rms < 0.6);
        CHECK(r.far_valid == 0);
        CHECK(r.missed <= r.visible / 50);
    }
}
