// The virtual camera's frames: the same with the noise drawn ahead on a worker thread as drawn
// inline, and each frame shows its own spots only (the cached background is restored).
#include <doctest/doctest.h>

#include <cmath>

#include "vision/virtual_camera.h"

using namespace gl::vision;

namespace {

// Five looks: the default spot; a streaked, blooming LED; reflections, a glint, dropouts and a
// hidden window; no noise; the noise from a pool.
VirtualCameraConfig config(int which) {
    VirtualCameraConfig vc;
    vc.intrinsics = vc.intrinsics.scaled_to({320, 240});
    vc.seed = 11 + which;
    if (which == 1) {
        vc.set_led_look(random_led_look(3, 320));
        vc.exposure_s = 0.01;
        vc.led_bloom_fraction = 0.1;
    }
    if (which == 2) {
        vc.dropout_probability = 0.3;
        vc.extra_spots.push_back({true, 18, -12, 0, 5.0, 120});
        vc.extra_spots.push_back({false, 450, 300, 0, 1.4, 25});
        vc.led_hidden_s.push_back({0.5, 0.7});
        vc.exposure_s = 0.02;
    }
    if (which == 3) {
        vc.noise_sigma = 0;
        vc.exposure_s = 0.01;
    }
    if (which == 4) {
        vc.noise_pool_frames = 8;
        vc.exposure_s = 0.01;
    }
    return vc;
}

constexpr int kLooks = 5;

int differing_pixels(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a != b); }

}  // namespace

TEST_CASE("noise drawn ahead on a worker gives the frames and the cv::theRNG state of the inline camera") {
    for (int which = 0; which < kLooks; ++which) {
        CAPTURE(which);
        VirtualCameraConfig inline_cfg = config(which), ahead_cfg = config(which);
        ahead_cfg.noise_ahead = true;
        VirtualCamera inline_cam(ArenaSpec::default_arena(), inline_cfg);
        VirtualCamera ahead_cam(ArenaSpec::default_arena(), ahead_cfg);
        int visible = 0;
        for (int k = 0; k < 40; ++k) {
            const double t = k / 30.0, x = 100 + 9.3 * k, y = 150 + 60 * std::sin(3 * t);
            RenderTruth ti, ta;
            const cv::Mat a = inline_cam.render(x, y, t, &ti);
            const uint64_t state_inline = cv::theRNG().state;
            const cv::Mat b = ahead_cam.render(x, y, t, &ta);
            REQUIRE(differing_pixels(a, b) == 0);
            CHECK(cv::theRNG().state == state_inline);
            CHECK(ti.led_visible == ta.led_visible);
            visible += ta.led_visible;
        }
        if (which == 2) CHECK(visible < 35);  // dropouts and the hidden window did happen
        else CHECK(visible == 40);
    }
}

TEST_CASE("a frame shows its own spots only: nothing is left where the previous frame had the LED") {
    for (int which = 0; which < kLooks; ++which) {
        CAPTURE(which);
        VirtualCameraConfig vc = config(which);
        vc.exposure_s = 0;  // no streak: the second frame's LED does not depend on the first
        VirtualCamera here(ArenaSpec::default_arena(), vc), there(ArenaSpec::default_arena(), vc);
        // Same seed, so the same noise; the first frames' LEDs are far apart, `here`'s a few mm
        // from the second frames' LED (the spots' pixel boxes overlap).
        const cv::Mat h0 = here.render(304, 203, 0.0), t0 = there.render(480, 300, 0.0);
        CHECK(differing_pixels(h0, t0) > 20);
        const cv::Mat h1 = here.render(300, 200, 1.0), t1 = there.render(300, 200, 1.0);
        CHECK(differing_pixels(h1, t1) == 0);
    }
}

TEST_CASE("pooled noise: every pixel N(0, sigma), white across the frame, uncorrelated between frames") {
    VirtualCameraConfig vc = config(4);
    vc.noise_sigma = 3;
    vc.dropout_probability = 1;  // no LED: the frame is the background and the noise
    VirtualCamera cam(ArenaSpec::default_arena(), vc);
    cv::Mat bg8;
    cam.background().convertTo(bg8, CV_32F);
    std::vector<cv::Mat> noise;
    for (int k = 0; k < 12; ++k) {
        cv::Mat f;
        cam.render(300, 200, k / 30.0).convertTo(f, CV_32F);
        noise.push_back(f - bg8);
    }
    const auto corr = [](const cv::Mat& a, const cv::Mat& b) {
        cv::Scalar ma, sa, mb, sb;
        cv::meanStdDev(a, ma, sa);
        cv::meanStdDev(b, mb, sb);
        return (cv::mean((a - ma[0]).mul(b - mb[0]))[0]) / (sa[0] * sb[0]);
    };
    for (size_t k = 0; k < noise.size(); ++k) {
        cv::Scalar m, sd;
        cv::meanStdDev(noise[k], m, sd);
        CHECK(std::fabs(m[0]) < 0.05);
        CHECK(sd[0] == doctest::Approx(std::sqrt(9 + 1.0 / 12)).epsilon(0.03));  // + the 8-bit rounding
        const cv::Mat& n = noise[k];
        CHECK(std::fabs(corr(n.colRange(0, n.cols - 1), n.colRange(1, n.cols))) < 0.02);  // neighbours
        if (k > 0) CHECK(std::fabs(corr(noise[k - 1], n)) < 0.02);                        // frames
    }
}
