// One steered trial in the sim world, measured on the twin's ground truth: how far the robot
// turned (its heading, unwrapped) and how far it went, per gait cycle. What a homing controller
// is tuned on (the tests in tests/simworld and bench/simworld/steer_bench). Header-only: the
// users link gaitlab_simworld and gaitlab_link.
#pragma once
#include <chrono>
#include <cmath>
#include <string>

#include "link/client.h"
#include "simworld/sim_world.h"

namespace gl::simworld {

struct SteeredWalk {
    double heading_change_deg = 0;  // counter-clockwise from above positive, unwrapped
    double displacement_mm = 0;     // the LED, start to end
    double path_mm = 0;             // the LED's path length, sampled every 50 ms
    double radius_mm = 0;           // displacement / (2 sin(turn / 2)): the arc's radius, 0 when straight
    int cycles = 0;
    std::string end_reason;  // TRIAL_DONE's
    bool fell = false;
    double deg_per_cycle() const { return cycles ? heading_change_deg / cycles : 0; }
    double mm_per_cycle() const { return cycles ? displacement_mm / cycles : 0; }
};

// A fresh world (camera off, no walls, no recentering: the robot turns freely), the robot
// standing at the arena centre, then SET_GAIT g, SET_STEERING left/right, START_TRIAL cycles in
// direction. Throws what the link throws.
inline SteeredWalk steered_walk(const proto::GaitWire& g, int8_t left_pct, int8_t right_pct, int cycles,
                                int8_t direction = 1, SimWorldOptions o = {}) {
    using namespace std::chrono_literals;
    o.camera.enabled = false;
    o.walls = false;
    o.auto_recenter = false;
    SimWorld w(o);
    w.start();
    link::ClientOptions co;
    co.port = w.port_path();
    co.keepalive_period = 10ms;
    link::Client c(co);
    c.connect();
    proto::HoldPoseWire stand{};
    stand.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        proto::hold_foot_x(stand, leg) = static_cast<int16_t>(std::lround(o.robot.path.x_offset_mm * 100));
        proto::hold_foot_y(stand, leg) = static_cast<int16_t>(std::lround(-o.robot.path.stance_height_mm * 100));
    }
    c.set_keepalive(true);
    c.hold_pose(stand);
    w.wait_until(w.time_s() + 0.5);
    c.set_gait(g);
    c.set_steering(left_pct, right_pct);
    const twin::LedPose p0 = w.led_truth();
    const double t0 = w.time_s();
    c.start_trial(static_cast<uint16_t>(cycles), direction);
    SteeredWalk r;
    r.cycles = cycles;
    double heading = p0.heading_rad, last_x = p0.x_mm, last_y = p0.y_mm, turned = 0;
    const double t_end = t0 + cycles * g.period_ms / 1000.0;
    for (double t = t0 + 0.05; t < t_end + 0.05 && w.running(); t += 0.05) {
        w.wait_until(t);
        const twin::LedPose p = w.led_truth();
        turned += std::remainder(p.heading_rad - heading, 2 * M_PI);
        heading = p.heading_rad;
        r.path_mm += std::hypot(p.x_mm - last_x, p.y_mm - last_y);
        last_x = p.x_mm, last_y = p.y_mm;
    }
    const auto done = c.wait_trial_done(20s);
    c.set_keepalive(false);
    r.heading_change_deg = turned * 180.0 / M_PI;
    r.displacement_mm = std::hypot(last_x - p0.x_mm, last_y - p0.y_mm);
    const double half = std::fabs(std::sin(turned / 2));
    r.radius_mm = half > 1e-3 ? r.displacement_mm / (2 * half) : 0;
    r.end_reason = done ? proto::end_reason_name(done->end_reason) : "no TRIAL_DONE";
    r.fell = w.stats().fallen;
    w.stop();
    return r;
}

}  // namespace gl::simworld
