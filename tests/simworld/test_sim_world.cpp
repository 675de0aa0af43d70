#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "core/firmware.h"
#include "emulated_board.h"
#include "sim_test_util.h"

using namespace gl;
using namespace simtest;

namespace {

double wall_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("the pty speaks HELLO to gl::link::Client (the real firmware on the board)") {
    const simworld::SimWorldOptions o = fast_options(false, false);
    simworld::SimWorld w(o);
    w.start();
    auto c = connect(w);
    const proto::HelloBody h = c->hello();
    CHECK(h.proto_major == proto::kProtocolMajor);
    CHECK(h.fw_version == kFirmwareVersion);
    CHECK((h.flags & proto::kHelloFlagCurrentSensorOk) != 0);
    const uint32_t up = c->ping();
    // The reply leaves the board during a step and the world publishes its clock after the
    // step's physics, so the uptime may be up to one step ahead of time_s() (seen on a loaded
    // machine: 15 ms against 14).
    CHECK(up <= static_cast<uint32_t>(w.time_s() * 1000 + o.timestep_s * 1000) + 1);
    CHECK(w.error().empty());
}

namespace {

// One 7-cycle trial of the paper's active gait; returns the tracked dx.
double paper_trial(const simworld::SimWorldOptions& options, double max_rms_mm) {
    // No recentering: it resets the twin's energy, which is compared with the firmware's W after
    // TRIAL_DONE (a +150 mm walk from the centre ends within the recenter margin).
    simworld::SimWorldOptions o = options;
    o.auto_recenter = false;
    simworld::SimWorld w(o);
    std::mutex m;
    std::vector<simworld::FrameRecord> frames;
    w.on_frame([&](const simworld::FrameRecord& r) {
        std::lock_guard l(m);
        frames.push_back(r);
    });
    w.start();
    auto c = connect(w);
    c->hold_pose(standing(o.robot));
    REQUIRE(w.wait_until(w.time_s() + 0.5, 20));
    c->set_gait(gl::proto::paper_active_gait_wire());
    c->set_keepalive(true);
    w.poses().flush();
    const auto wall0 = std::chrono::steady_clock::now();
    const double t_start = w.time_s();
    c->start_trial(7, 1);
    // Collect the track the way the trial runner does: samples until 7T of virtual time.
    std::vector<vision::PoseSample> track;
    vision::PoseSample s;
    while (w.poses().next(s, 1.0)) {
        track.push_back(s);
        if (s.t_s > t_start + 7 * 0.79) break;
    }
    auto done = c->wait_trial_done(20s);
    const double wall = wall_since(wall0);
    c->set_keepalive(false);
    REQUIRE(done);
    const double sim = w.time_s() - t_start;
    w.stop();
    CHECK(w.error().empty());
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::completed));
    CHECK(uint16_t(done->cycles_done) == 7);
    CHECK(uint32_t(done->duration_ms) == doctest::Approx(5530).epsilon(0.01));
    CHECK(int32_t(done->energy_uj) > 0);
    CHECK(int32_t(done->charge_uas) > 0);
    // W is the twin's: a few watts for 5.5 s (the twin alone: ~38 J for this gait).
    CHECK(done->energy_uj * 1e-6 == doctest::Approx(w.twin().energy_j()).epsilon(0.25));
    REQUIRE(track.size() > 150);  // 30 fps x 5.5 s
    std::vector<vision::PoseSample> valid;
    for (const auto& p : track)
        if (p.valid) valid.push_back(p);
    REQUIRE(valid.size() > 0.95 * track.size());
    for (size_t i = 1; i < track.size(); ++i) CHECK(track[i].t_s > track[i - 1].t_s);
    const double dx = valid.back().x_mm - valid.front().x_mm;
    MESSAGE("tracked dx = ", dx, " mm, dy = ", valid.back().y_mm - valid.front().y_mm,
            " mm; W = ", done->energy_uj * 1e-6, " J (twin ", w.twin().energy_j(), " J); speed-up x", sim / wall);
    CHECK(dx > 50);
    // Every tracked frame against the twin's ground truth at that instant.
    double worst = 0, sum2 = 0;
    int n = 0;
    for (const auto& f : frames) {
        if (!f.sample.valid) continue;
        const double e = std::hypot(f.sample.x_mm - f.truth_x_mm, f.sample.y_mm - f.truth_y_mm);
        worst = std::max(worst, e);
        sum2 += e * e;
        ++n;
    }
    REQUIRE(n > 150);
    MESSAGE("tracking error vs twin truth: rms ", std::sqrt(sum2 / n), " mm, max ", worst, " mm over ", n, " frames");
    CHECK(worst < 2.0);
    CHECK(std::sqrt(sum2 / n) < max_rms_mm);
    const auto st = w.stats();
    MESSAGE("stats: render ", st.render_ms, " ms, track ", st.track_ms, " ms per frame");
    CHECK(sim / wall > 1.0);  // the sim runs faster than real time (figures: docs/simworld.md)
    return dx;
}

}  // namespace

TEST_CASE("paper active gait, 7 cycles: TRIAL_DONE with energy, the tracked LED walks forward on the twin's truth") {
    simworld::SimWorldOptions o = fast_options(true);
    const double dx_fast = paper_trial(o, 0.8);  // defaults: 2 ms physics, 320x240 camera
    o.timestep_s = 0.001;
    o.camera.width = 640, o.camera.height = 480;
    const double dx_fine = paper_trial(o, 0.3);  // the twin's own 1 ms step, the vision's 640x480
    MESSAGE("dx at 2 ms / 320x240: ", dx_fast, " mm; at 1 ms / 640x480: ", dx_fine, " mm");
    CHECK(dx_fast == doctest::Approx(dx_fine).epsilon(0.15));  // 2 ms physics walks like 1 ms
}

TEST_CASE("a standing robot gives a still track") {
    simworld::SimWorldOptions o = fast_options(true);
    simworld::SimWorld w(o);
    w.start();
    auto c = connect(w);
    c->hold_pose(standing(o.robot));
    c->set_keepalive(true);
    REQUIRE(w.wait_until(w.time_s() + 0.5, 20));
    w.poses().flush();
    const double t0 = w.time_s();
    std::vector<vision::PoseSample> track;
    vision::PoseSample s;
    while (w.poses().next(s, 1.0) && s.t_s < t0 + 3.0)
        if (s.valid) track.push_back(s);
    c->set_keepalive(false);
    REQUIRE(track.size() > 80);
    double minx = 1e9, maxx = -1e9, miny = 1e9, maxy = -1e9;
    for (const auto& p : track) {
        minx = std::min(minx, p.x_mm), maxx = std::max(maxx, p.x_mm);
        miny = std::min(miny, p.y_mm), maxy = std::max(maxy, p.y_mm);
    }
    MESSAGE("standing: x spread ", maxx - minx, " mm, y spread ", maxy - miny, " mm");
    // The LED's look is drawn from the world's seed (SimCameraOptions::random_led_look): at
    // 320 x 240 the tracker's noise over the drawn looks reaches ~1.5 mm peak to peak.
    CHECK(maxx - minx < 1.5);
    CHECK(maxy - miny < 1.5);
    CHECK(track.front().x_mm == doctest::Approx(o.start_x_mm).epsilon(0.05));
    CHECK(track.front().y_mm == doctest::Approx(o.start_y_mm).epsilon(0.05));
}

TEST_CASE("the silence guard: a host that stops talking mid-trial triggers the firmware failsafe") {
    simworld::SimWorld w(fast_options(false, false));
    w.start();
    auto c = connect(w);
    c->set_gait(gl::proto::paper_active_gait_wire());
    // No keepalive: after START_TRIAL's ACK the host says nothing.
    const double t0 = w.time_s();
    const auto wall0 = std::chrono::steady_clock::now();
    c->start_trial(7, 1);
    auto done = c->wait_trial_done(10s);
    REQUIRE(done);
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::failsafe));
    CHECK(uint32_t(done->duration_ms) >= 500);
    CHECK(uint32_t(done->duration_ms) < 1500);  // 500 ms after the last host byte (a loaded machine may retransmit)
    const auto st = w.stats();
    MESSAGE("failsafe after ", done->duration_ms, " ms board time, ", wall_since(wall0), " s wall; guard waits ",
            st.guard_waits, ", timeouts ", st.guard_timeouts);
    CHECK(st.guard_timeouts >= 1);  // the guard waited for the host and gave up: the board moved on
    CHECK(w.time_s() - t0 > 0.5);
}

TEST_CASE("the silence guard holds the board back while the host is alive but slow") {
    simworld::SimWorld w(fast_options(false, false));
    w.start();
    auto c = connect(w);
    c->set_gait(gl::proto::paper_active_gait_wire());
    c->start_trial(3, 1);
    // A host busy for 150 ms of wall time between PINGs (longer than the failsafe at x20 speed).
    for (int i = 0; i < 15; ++i) {
        std::this_thread::sleep_for(150ms);
        c->ping();
    }
    auto done = c->wait_trial_done(10s);
    REQUIRE(done);
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::completed));
    CHECK(w.stats().guard_waits >= 3);
    CHECK(w.stats().guard_timeouts == 0);
}

TEST_CASE("lock-step: a host silent after START_TRIAL sees the failsafe 500 ms of virtual time later, every time") {
    auto failsafe_run = [] {
        simworld::SimWorld w(fast_options(false));
        w.start();
        auto c = connect(w);
        c->set_gait(gl::proto::paper_active_gait_wire());
        c->start_trial(7, 1);  // no keepalive: after START_TRIAL's ACK the host says nothing
        const double t_ack = w.time_s();
        auto done = c->wait_trial_done(10s);  // virtual time: the world runs while the host waits
        REQUIRE(done);
        CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::failsafe));
        // The board's 500 ms count from the START_TRIAL frame, which reached it before its ACK
        // left (the ACK's 8 bytes take ~0.7 ms at 115200 baud).
        CHECK(uint32_t(done->duration_ms) >= 500);
        CHECK(uint32_t(done->duration_ms) <= 510);
        CHECK(w.time_s() - t_ack >= 0.49);
        CHECK(w.stats().guard_waits == 0);  // no guard: the world never ran ahead of the host
        return std::make_pair(uint32_t(done->duration_ms), int64_t(done->energy_uj));
    };
    const auto a = failsafe_run(), b = failsafe_run();
    MESSAGE("failsafe after ", a.first, " ms, ", a.second, " uJ");
    CHECK(a == b);
}

TEST_CASE("lock-step: two worlds with one seed give the same trial, frame for frame") {
    auto trial = [] {
        simworld::SimWorldOptions o = fast_options(true);
        simworld::SimWorld w(o);
        w.start();
        auto c = connect(w, 150);
        c->hold_pose(standing(o.robot));
        REQUIRE(w.wait_until(w.time_s() + 0.5));
        c->set_gait(gl::proto::paper_active_gait_wire());
        c->set_keepalive(true);
        w.poses().flush();
        c->start_trial(3, 1);
        std::vector<vision::PoseSample> track;
        vision::PoseSample s;
        while (track.size() < 60 && w.poses().next(s, 1.0)) track.push_back(s);
        auto done = c->wait_trial_done(10s);
        REQUIRE(done);
        CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::completed));
        return std::make_pair(track, *done);
    };
    const auto a = trial(), b = trial();
    REQUIRE(a.first.size() == 60);
    REQUIRE(b.first.size() == 60);
    for (size_t i = 0; i < a.first.size(); ++i) {
        CAPTURE(i);
        CHECK(a.first[i].t_s == b.first[i].t_s);
        CHECK(a.first[i].valid == b.first[i].valid);
        CHECK(a.first[i].x_mm == b.first[i].x_mm);
        CHECK(a.first[i].y_mm == b.first[i].y_mm);
    }
    CHECK(a.first.back().x_mm - a.first.front().x_mm > 20);  // it walked
    CHECK(int64_t(a.second.energy_uj) == int64_t(b.second.energy_uj));
    CHECK(uint32_t(a.second.duration_ms) == uint32_t(b.second.duration_ms));
    CHECK(uint32_t(a.second.samples) == uint32_t(b.second.samples));
}

TEST_CASE("PoseStream: timeouts in virtual time, no deadlock after stop") {
    SUBCASE("camera off: next() waits until the sim clock passes now + timeout") {
        simworld::SimWorldOptions o = fast_options(false);
        o.guard_ms = 0;  // no host in this test
        simworld::SimWorld w(o);
        vision::PoseSample s;
        CHECK_FALSE(w.poses().next(s, 1.0));  // not started: false at once
        w.start();
        const double t0 = w.time_s();
        CHECK_FALSE(w.poses().next(s, 0.5));
        CHECK(w.time_s() >= t0 + 0.5);
        w.stop();
        const auto wall0 = std::chrono::steady_clock::now();
        CHECK_FALSE(w.poses().next(s, 1000.0));
        CHECK(wall_since(wall0) < 0.5);
    }
    SUBCASE("camera on: a sample per frame; after flush only frames taken later; stop ends the stream") {
        simworld::SimWorldOptions o = fast_options(true, false);  // stopped by another thread
        o.guard_ms = 0;
        simworld::SimWorld w(o);
        w.start();
        vision::PoseSample s;
        REQUIRE(w.poses().next(s, 1.0));
        REQUIRE(w.wait_until(0.5, 20));
        w.poses().flush();
        const double tf = w.time_s();
        REQUIRE(w.poses().next(s, 1.0));
        CHECK(s.t_s >= tf);
        // A timeout shorter than a frame period still sees the next frame or returns false.
        int got = 0;
        for (int i = 0; i < 10; ++i) got += w.poses().next(s, 0.01) ? 1 : 0;
        CHECK(got >= 2);
        std::thread stopper([&] {
            while (w.time_s() < tf + 1.0) std::this_thread::yield();
            w.stop();
        });
        const auto wall0 = std::chrono::steady_clock::now();
        while (w.poses().next(s, 1e6)) {
        }
        CHECK(wall_since(wall0) < 5.0);
        stopper.join();
    }
}

TEST_CASE("the vision thread gives exactly the samples of the inline pipeline (same seed)") {
    auto run = [](bool thread) {
        simworld::SimWorldOptions o = fast_options(true, false);  // lock-step runs the vision inline
        o.guard_ms = 0;
        o.vision_thread = thread;
        o.start_heading_rad = 0.3;
        simworld::SimWorld w(o);
        std::vector<simworld::FrameRecord> frames;
        w.on_frame([&](const simworld::FrameRecord& r) { frames.push_back(r); });
        w.start();
        w.wait_until(1.0, 30);
        w.stop();
        frames.resize(std::min<size_t>(frames.size(), 30));  // the first second
        return frames;
    };
    const auto a = run(true), b = run(false);
    REQUIRE(a.size() == 30);
    REQUIRE(b.size() == 30);
    for (size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].t_s == b[i].t_s);
        CHECK(a[i].sample.valid == b[i].sample.valid);
        CHECK(a[i].sample.x_mm == b[i].sample.x_mm);
        CHECK(a[i].sample.y_mm == b[i].sample.y_mm);
    }
}

TEST_CASE("arena walls keep a robot walking at the border inside the 600 x 400 mm arena") {
    // The front plate's edge is 100 mm ahead of the LED (the back hinge); from x = 430 it has
    // 70 mm to the wall, and 7 cycles of the paper gait make ~150 mm.
    auto walk = [](bool walls) {
        simworld::SimWorldOptions o = fast_options(false);
        o.walls = walls;
        o.auto_recenter = false;  // see where it ends
        o.start_x_mm = 430;
        simworld::SimWorld w(o);
        w.start();
        auto c = connect(w);
        c->hold_pose(standing(o.robot));
        c->set_gait(gl::proto::paper_active_gait_wire());
        c->set_keepalive(true);
        c->start_trial(7, 1);
        auto done = c->wait_trial_done(20s);
        c->set_keepalive(false);
        REQUIRE(done);
        w.stop();
        return w.twin().led_pose().x_mm;
    };
    const double with = walk(true), without = walk(false);
    MESSAGE("LED after 7 cycles towards the +x wall from x = 430: ", with, " mm with walls, ", without, " without");
    CHECK(without > 540);
    CHECK(with < 600 - 95);
    CHECK(with > 440);
}

TEST_CASE("reset_robot puts the twin back at a pose while the board keeps its state") {
    simworld::SimWorldOptions o = fast_options(false);
    simworld::SimWorld w(o);
    w.start();
    auto c = connect(w);
    c->hold_pose(standing(o.robot));
    c->set_keepalive(true);
    CHECK(w.take_interventions().empty());  // the placement at start() is the set-up, not a carry
    w.reset_robot(200, 150, M_PI, "test: carried to (200, 150)");
    REQUIRE(w.wait_until(w.time_s() + 0.2, 20));
    const auto carries = w.take_interventions();
    REQUIRE(carries.size() == 1);
    CHECK(carries[0].reason == "test: carried to (200, 150)");
    CHECK(carries[0].from_x_mm == doctest::Approx(o.start_x_mm).epsilon(0.02));
    CHECK(carries[0].to_x_mm == 200);
    CHECK(w.take_interventions().empty());  // taken once
    const auto p = w.led_truth();
    CHECK(p.x_mm == doctest::Approx(200).epsilon(0.02));
    CHECK(p.y_mm == doctest::Approx(150).epsilon(0.02));
    CHECK(std::abs(std::remainder(p.heading_rad - M_PI, 2 * M_PI)) < 0.05);
    CHECK(c->status().state == static_cast<uint8_t>(proto::DeviceState::holding_pose));
    c->set_keepalive(false);
}

TEST_CASE("auto recenter: after a trial that ends near the border the robot is carried back to the start") {
    simworld::SimWorldOptions o = fast_options(false);
    o.auto_recenter = true;
    o.start_x_mm = 420;  // 30 mm inside the 150 mm margin's limit; 6 cycles take it to the wall
    simworld::SimWorld w(o);
    w.start();
    auto c = connect(w);
    c->hold_pose(standing(o.robot));
    c->set_gait(gl::proto::paper_active_gait_wire());
    c->set_keepalive(true);
    c->start_trial(6, 1);
    double x_during = 0;
    while (c->status().state == static_cast<uint8_t>(proto::DeviceState::running_trial))
        x_during = std::max(x_during, w.led_truth().x_mm);
    auto done = c->wait_trial_done(20s);
    REQUIRE(done);
    REQUIRE(w.wait_until(w.time_s() + 0.2, 20));
    c->set_keepalive(false);
    const auto p = w.led_truth();
    MESSAGE("max LED x during the trial ", x_during, " mm; after it (", p.x_mm, ", ", p.y_mm, ")");
    CHECK(x_during > 450);
    CHECK(w.stats().recenters == 1);
    const auto carries = w.take_interventions();  // logged for the host, with the reason
    REQUIRE(carries.size() == 1);
    CHECK(carries[0].reason.find("arena border") != std::string::npos);
    CHECK(carries[0].from_x_mm > 450);
    CHECK(std::abs(p.x_mm - o.start_x_mm) < 5);  // back at the start pose, standing
    CHECK(std::abs(p.y_mm - o.start_y_mm) < 5);
    CHECK_FALSE(w.stats().fallen);
}
