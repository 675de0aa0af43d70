// LED tracker on rendered frames: sub-pixel centroid accuracy, rejection of reflections and a
// second bright spot, the lost state and re-acquisition.
#include <doctest/doctest.h>

#include <cmath>

#include "vision/led_tracker.h"
#include "vision/virtual_camera.h"

using namespace gl::vision;

// An arena without tags: the tracker alone, nothing else bright in view.
static ArenaSpec bare_arena() {
    ArenaSpec a = ArenaSpec::default_arena();
    a.tags.clear();
    return a;
}

TEST_CASE("centroid of the rendered LED spot is within a few hundredths of a pixel") {
    VirtualCameraConfig vc;
    VirtualCamera cam(bare_arena(), vc);
    LedTracker tr;
    double s2 = 0, mx = 0;
    int n = 0;
    for (int k = 0; k < 150; ++k) {
        double t = k / 30.0;
        // Slow diagonal sweep: every sub-pixel phase is visited.
        RenderTruth truth;
        cv::Mat f = cam.render(120 + 2.37 * k, 60 + 1.71 * k, t, &truth);
        LedObservation o = tr.update(f, t);
        REQUIRE(o.valid);
        double e = cv::norm(o.px - truth.led_px);
        s2 += e * e;
        mx = std::max(mx, e);
        ++n;
    }
    CHECK(std::sqrt(s2 / n) < 0.07);  // ~0.09 mm on the floor; noise sigma 2 grey levels
    CHECK(mx < 0.15);
}

TEST_CASE("a broad reflection next to the LED and a dim glint are rejected") {
    VirtualCameraConfig vc;
    vc.extra_spots.push_back({true, 18, -12, 0, 5.0, 120});   // glossy reflection, broad
    vc.extra_spots.push_back({false, 450, 300, 0, 1.4, 25});  // faint glint, LED-sized
    VirtualCamera cam(bare_arena(), vc);
    LedTracker tr;
    int rejected = 0;
    for (int k = 0; k < 90; ++k) {
        double t = k / 30.0;
        RenderTruth truth;
        cv::Mat f = cam.render(150 + 3 * k, 200 + 40 * std::sin(t), t, &truth);
        LedObservation o = tr.update(f, t);
        REQUIRE(o.valid);
        CHECK(cv::norm(o.px - truth.led_px) < 0.6);
        rejected += o.rejected;
    }
    CHECK(rejected > 0);  // the reflection was a candidate and the size gate turned it down
}

TEST_CASE("a second bright spot elsewhere does not steal the lock") {
    VirtualCameraConfig vc;
    VirtualCamera plain(bare_arena(), vc);
    VirtualCameraConfig vc2 = vc;
    // As bright and as small as the LED: only plausible motion tells them apart.
    vc2.extra_spots.push_back({false, 480, 320, 50, 1.4, 200});
    VirtualCamera twin_spot(bare_arena(), vc2);
    LedTracker tr;
    for (int k = 0; k < 120; ++k) {
        double t = k / 30.0;
        RenderTruth truth;
        double x = 100 + 2 * k, y = 100 + k;
        // The second spot switches on after the lock and stays on.
        cv::Mat f = k < 10 ? plain.render(x, y, t, &truth) : twin_spot.render(x, y, t, &truth);
        LedObservation o = tr.update(f, t);
        REQUIRE(o.valid);
        CHECK(cv::norm(o.px - truth.led_px) < 0.3);
    }
}

TEST_CASE("the tracker reports lost while the LED is hidden and re-acquires it") {
    VirtualCameraConfig vc;
    VirtualCamera cam(bare_arena(), vc);
    VirtualCameraConfig hidden_cfg = vc;
    hidden_cfg.dropout_probability = 1.0;  // LED occluded in every frame
    VirtualCamera hidden(bare_arena(), hidden_cfg);
    LedTracker tr;
    double t = 0;
    for (int k = 0; k < 10; ++k, t += 1 / 30.0) REQUIRE(tr.update(cam.render(200 + k, 150, t), t).valid);
    CHECK(tr.state() == TrackState::Tracking);
    int invalid = 0;
    for (int k = 0; k < 12; ++k, t += 1 / 30.0) {
        LedObservation o = tr.update(hidden.render(210 + k, 150, t), t);
        invalid += !o.valid;
        if (k == 0) CHECK(o.state == TrackState::Coasting);
    }
    CHECK(invalid == 12);
    CHECK(tr.state() == TrackState::Lost);
    RenderTruth truth;
    LedObservation o = tr.update(cam.render(225, 152, t, &truth), t);
    CHECK(o.valid);
    CHECK(o.state == TrackState::Tracking);
    CHECK(cv::norm(o.px - truth.led_px) < 0.2);
}

TEST_CASE("re-acquisition after a short loss ignores a spot the LED could not have reached") {
    VirtualCameraConfig vc;
    VirtualCameraConfig hidden_cfg = vc;
    hidden_cfg.dropout_probability = 1.0;
    hidden_cfg.extra_spots.push_back({false, 560, 360, 50, 1.4, 200});  // a lamp far away
    VirtualCamera cam(bare_arena(), vc), hidden(bare_arena(), hidden_cfg);
    LedTracker tr;
    double t = 0;
    for (int k = 0; k < 5; ++k, t += 1 / 30.0) tr.update(cam.render(60, 60, t), t);
    for (int k = 0; k < 8; ++k, t += 1 / 30.0) CHECK_FALSE(tr.update(hidden.render(60, 60, t), t).valid);
    CHECK(tr.state() == TrackState::Lost);
}
