// Helpers for the sim world tests: the paper's gait, the standing pose, a connected client.
#pragma once
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "protocol/paper_gaits.h"
#include "link/client.h"
#include "simworld/sim_world.h"

namespace simtest {

using namespace std::chrono_literals;

// Every foot at the standing point, back flat.
inline gl::proto::HoldPoseWire standing(const gl::RobotConfig& r) {
    gl::proto::HoldPoseWire h{};
    h.mode = gl::proto::kHoldFootTargets;
    for (int leg = 0; leg < 4; ++leg) {
        h.value[2 * leg] = static_cast<int16_t>(std::lround(r.path.x_offset_mm * 100));
        h.value[2 * leg + 1] = static_cast<int16_t>(std::lround(-r.path.stance_height_mm * 100));
    }
    return h;
}

// The defaults (2 ms physics, 320x240 @ 30 fps), camera on or off; lock-step (the world runs
// while the test waits, in virtual time) unless a test looks at the free-running loop.
inline gl::simworld::SimWorldOptions fast_options(bool camera = true, bool lockstep = true) {
    gl::simworld::SimWorldOptions o;
    o.camera.enabled = camera;
    o.lockstep = lockstep;
    return o;
}

// A client on the world's port: driven by the world in lock-step mode (keepalive every
// keepalive_ms of virtual time), over the pty otherwise.
inline std::unique_ptr<gl::link::Client> connect(gl::simworld::SimWorld& w, int keepalive_ms = 10) {
    gl::link::ClientOptions co;
    co.port = w.port_path();
    co.driver = w.link_driver();
    co.keepalive_period = std::chrono::milliseconds(keepalive_ms);
    auto c = std::make_unique<gl::link::Client>(co);
    c->connect();
    return c;
}

}  // namespace simtest
