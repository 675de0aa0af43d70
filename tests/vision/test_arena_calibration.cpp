// Tags rendered by the virtual camera, found by the real AprilTag detector; floor homography,
// camera pose and parallax correction against the ground truth; the pipeline objects.
#include <doctest/doctest.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <cmath>
#include <cstdlib>

#include "vision/arena_tracker.h"
#include "vision/camera_calibration.h"
#include "vision/capture_pose_stream.h"
#include "vision/tag_render.h"
#include "vision/virtual_camera.h"

using namespace gl::vision;

TEST_CASE("rendered tag cells match libapriltag's own tag image") {
    apriltag_family_t* fam = tag36h11_create();
    for (int id : {0, 7, 300}) {
        image_u8_t* im = apriltag_to_image(fam, id);
        TagCells c = tag36h11_cells(id);
        REQUIRE(im->width == 10);
        for (int y = 0; y < 10; ++y)
            for (int x = 0; x < 10; ++x) CHECK(c[size_t(y)][size_t(x)] == (im->buf[y * im->stride + x] != 0));
        // image_u8_destroy is not exported by Debian's .so; it frees exactly these two blocks.
        std::free(im->buf);
        std::free(im);
    }
    tag36h11_destroy(fam);
    CHECK_THROWS(tag36h11_cells(587));
}

TEST_CASE("the real detector finds the virtual camera's tags at the projected corners") {
    ArenaSpec a = ArenaSpec::default_arena();
    VirtualCameraConfig vc;
    vc.noise_sigma = 0;
    VirtualCamera cam(a, vc);
    TagDetector det;
    auto tags = det.detect(cam.render(300, 200, 0));
    REQUIRE(tags.size() == 4);
    for (const auto& d : tags) {
        auto w = a.find_tag(d.id)->corners();
        for (size_t k = 0; k < 4; ++k) CHECK(cv::norm(d.corners[k] - cam.project({w[k][0], w[k][1], 0})) < 0.3);
    }
}

static ArenaCalibration calibrated(const VirtualCamera& cam_in, VirtualCamera& cam, bool intrinsics) {
    TagDetector det;
    auto tags = det.detect(cam.render(300, 200, 0));
    Intrinsics in = intrinsics ? cam_in.config().intrinsics
                               : estimate_intrinsics_from_tags(tags, cam.arena(), cam.config().intrinsics.image_size);
    return calibrate_arena(tags, cam.arena(), in);
}

TEST_CASE("camera pose and floor mapping match the ground truth, parallax is corrected") {
    ArenaSpec a = ArenaSpec::default_arena();
    VirtualCameraConfig vc;
    VirtualCamera cam(a, vc);
    ArenaCalibration cal = calibrated(cam, cam, true);
    CHECK(cal.reprojection_rms_px < 0.3);
    CHECK(cv::norm(cal.pose.centre() - cam.pose().centre()) < 3.0);
    // Homography: floor points, no height.
    cv::Point2d q = cal.floor_point(cam.project({123, 321, 0}));
    CHECK(std::hypot(q.x - 123, q.y - 321) < 0.3);
    double worst_raw = 0, worst_corrected = 0;
    for (double x : {0.0, 300.0, 600.0})
        for (double y : {0.0, 200.0, 400.0}) {
            cv::Point2d px = cam.project({x, y, a.led_height_mm});
            cv::Point2d raw = cal.floor_point(px), fixed = cal.floor_projection(px, a.led_height_mm);
            worst_raw = std::max(worst_raw, std::hypot(raw.x - x, raw.y - y));
            worst_corrected = std::max(worst_corrected, std::hypot(fixed.x - x, fixed.y - y));
        }
    CHECK(worst_raw > 12);  // ~15-20 mm at the corners for 50 mm under a 1 m camera
    CHECK(worst_corrected < 0.4);
}

TEST_CASE("calibration needs two known tags and says which it saw") {
    ArenaSpec a = ArenaSpec::default_arena();
    std::vector<TagDetection> one(1);
    one[0].id = 2;
    std::vector<TagDetection> stranger(1);
    stranger[0].id = 99;
    Intrinsics in = VirtualCameraConfig::default_intrinsics();
    std::string e;
    try {
        calibrate_arena(stranger, a, in);
    } catch (const std::exception& x) {
        e = x.what();
    }
    CHECK(e.find("99") != std::string::npos);
    CHECK_THROWS_AS(calibrate_arena(one, a, in), std::runtime_error);
}

TEST_CASE("ArenaTracker: calibrates from the first frames, then LED floor positions within 0.5 mm") {
    ArenaSpec a = ArenaSpec::default_arena();
    VirtualCameraConfig vc;
    vc.tilt_deg = 8;
    VirtualCamera cam(a, vc);
    ArenaTrackerConfig cfg;
    cfg.intrinsics = vc.intrinsics;
    ArenaTracker tr(a, cfg);
    double t = 0, s2 = 0, mx = 0;
    int n = 0;
    for (int k = 0; k < 300; ++k, t += 1 / 30.0) {
        double x = 300 + 270 * std::sin(0.8 * t), y = 200 + 175 * std::sin(1.3 * t);
        RenderTruth truth;
        PoseSample s = tr.process(cam.render(x, y, t, &truth), t);
        if (k < cfg.calibration_frames - 1) {
            CHECK_FALSE(s.valid);
            continue;
        }
        INFO("frame ", k, " at (", x, ", ", y, ") state ", to_string(tr.last_observation().state));
        REQUIRE(s.valid);
        double e = std::hypot(s.x_mm - x, s.y_mm - y);
        s2 += e * e;
        mx = std::max(mx, e);
        ++n;
    }
    CHECK(std::sqrt(s2 / n) < 0.5);
    CHECK(mx < 2.0);
}

TEST_CASE("ArenaTracker throws a clear error when no tags are ever seen") {
    ArenaSpec a = ArenaSpec::default_arena();
    ArenaSpec no_tags = a;
    no_tags.tags.clear();
    VirtualCamera cam(no_tags, VirtualCameraConfig{});
    ArenaTrackerConfig cfg;
    cfg.calibration_timeout_frames = 3;
    ArenaTracker tr(a, cfg);
    tr.process(cam.render(300, 200, 0), 0);
    tr.process(cam.render(300, 200, 0.03), 0.03);
    CHECK_THROWS_WITH_AS(tr.process(cam.render(300, 200, 0.06), 0.06), doctest::Contains("detected ids: none"),
                         std::runtime_error);
}

TEST_CASE("CapturePoseStream over the sim source: samples match the scripted path") {
    ArenaSpec a = ArenaSpec::default_arena();
    SimSettings sim;
    sim.duration_s = 2;
    sim.frame_drop_probability = 0.1;
    LedPath path = demo_led_path(a);
    CapturePoseStream ps(std::make_unique<SimFrameSource>(a, sim), a);
    PoseSample s;
    int n = 0, gaps = 0;
    double worst = 0, last_t = -1;
    while (ps.next(s, 5.0)) {
        CHECK(s.t_s > last_t);
        last_t = s.t_s;
        // A dropped frame's slot is an invalid camera_gap sample; every frame's sample is valid.
        if (s.reason == SampleReason::camera_gap) {
            CHECK_FALSE(s.valid);
            ++gaps;
            continue;
        }
        REQUIRE(s.valid);
        cv::Point2d p = path(s.t_s);
        worst = std::max(worst, std::hypot(s.x_mm - p.x, s.y_mm - p.y));
        ++n;
    }
    CHECK(n > 40);
    CHECK(worst < 2.0);
    CHECK(ps.stats().dropped_source > 0);  // the sim dropped frames and the thread counted them
    CHECK(gaps > 0);
}

TEST_CASE("chessboard calibration recovers the virtual camera's intrinsics") {
    ChessboardSpec spec;
    Intrinsics truth = VirtualCameraConfig::default_intrinsics();
    ChessboardCalibrator cal(spec);
    unsigned seed = 3;
    for (const auto& p : chessboard_demo_poses(spec, 12)) cal.add_view(render_chessboard(truth, p, spec, 1.0, seed++));
    REQUIRE(cal.views() >= 10);
    Intrinsics in = cal.calibrate();
    CHECK(in.rms_px < 0.3);
    CHECK(in.K(0, 0) == doctest::Approx(800).epsilon(0.01));
    CHECK(in.K(1, 1) == doctest::Approx(801).epsilon(0.01));
    CHECK(in.K(0, 2) == doctest::Approx(322.5).epsilon(0.01));
    CHECK(in.dist.at<double>(0) == doctest::Approx(-0.12).epsilon(0.15));
}
