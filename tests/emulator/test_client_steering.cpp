// SET_STEERING and LIMP end to end: the host's link client (host/link) against the real firmware
// in gaitlab-emu over its pseudo-terminal. The gait has all four legs in phase, so the unsteered
// legs command the same pulses at every instant and a steered side shows in the TELEMETRY frames.
#include <doctest/doctest.h>

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <utility>
#include <vector>

#include "emu_process.h"
#include "link/client.h"
#include "protocol/version.h"

using namespace std::chrono_literals;
using gl::link::Client;
using gl::link::ClientOptions;
namespace proto = gl::proto;

namespace {

struct Emu {
    Emu() : proc({}) {
        REQUIRE(proc.started());
        path = proc.read_line();
        REQUIRE(!path.empty());
    }
    emu_test::EmuProcess proc;
    std::string path;
};

// All legs in phase (phi 0, psi 0.6), T = 400 ms, L = 30 mm, a flat back.
proto::GaitWire in_phase_gait() {
    proto::GaitWire g{};
    g.period_ms = 400;
    for (int i = 0; i < 5; ++i) g.duty[i] = i < 4 ? 6000 : 0;
    g.stride_cmm = 3000;
    return g;
}

// The telemetry frames as they arrive (the client's reader thread adds them).
struct Frames {
    std::mutex m;
    std::condition_variable cv;
    std::vector<proto::TelemetryWire> v;
    void add(const proto::TelemetryWire& t) {
        {
            std::lock_guard<std::mutex> l(m);
            v.push_back(t);
        }
        cv.notify_all();
    }
    std::vector<proto::TelemetryWire> take() {
        std::lock_guard<std::mutex> l(m);
        return std::exchange(v, {});
    }
    // Waits until n frames that pass keep() have arrived since the last take(); false on timeout
    // (the board's 20 ms frames come far faster than it).
    template <class Keep>
    bool wait_for(int n, Keep keep, std::chrono::milliseconds timeout = 5s) {
        std::unique_lock<std::mutex> l(m);
        return cv.wait_for(l, timeout, [&] { return std::count_if(v.begin(), v.end(), keep) >= n; });
    }
};

// Left (LH, LF: channels 0..3) and right (RH, RF: 4..7) command the same pulses.
bool sides_equal(const proto::TelemetryWire& t) {
    for (int c = 0; c < 4; ++c)
        if (uint16_t(t.servo_us[c]) != uint16_t(t.servo_us[c + 4])) return false;
    return true;
}
bool running(const proto::TelemetryWire& t) { return t.state == uint8_t(proto::DeviceState::running_trial); }
bool any(const proto::TelemetryWire&) { return true; }

struct Counts {
    int running = 0, equal = 0;
};
Counts count(const std::vector<proto::TelemetryWire>& v) {
    Counts c;
    for (const auto& t : v) {
        if (!running(t)) continue;
        ++c.running;
        c.equal += sides_equal(t);
    }
    return c;
}

}  // namespace

TEST_CASE("client: SET_STEERING steers a side in the trial, before it and during it, over the pty") {
    Emu emu;
    ClientOptions o;
    o.port = emu.path;
    Client c(o);
    const proto::HelloBody h = c.connect();
    CHECK(h.proto_minor == 2);
    CHECK(c.speaks(2));
    auto frames = std::make_shared<Frames>();
    c.on_telemetry([frames](const proto::TelemetryWire& t) { frames->add(t); });
    c.set_link_config(500, 20);
    c.set_gait(in_phase_gait());
    c.set_keepalive(true);

    // Unsteered: both sides the same at every frame.
    c.start_trial(5, 1);
    REQUIRE(c.wait_trial_done(5s).has_value());
    Counts straight = count(frames->take());
    CHECK(straight.running >= 60);
    CHECK(straight.equal == straight.running);

    // 100/-100 before the trial: the right side walks the mirrored path from the first frame.
    c.set_steering(100, -100);
    c.start_trial(5, 1);
    REQUIRE(c.wait_trial_done(5s).has_value());
    Counts turn = count(frames->take());
    CHECK(turn.running >= 60);
    CHECK(turn.equal < turn.running / 4);

    // The trial's end restored 100/100; a change during the trial takes within a cycle.
    c.start_trial(10, 1);
    REQUIRE(frames->wait_for(30, running));  // 600 ms of the trial
    // From the first 10 frames on: the trial starts from the standing pose the turning trial
    // ended in, which the right side, mirrored at its end, reaches at the slew limit a little later.
    std::vector<proto::TelemetryWire> first = frames->take();
    const auto from = std::find_if(first.begin(), first.end(), running);
    REQUIRE(first.end() - from >= 30);
    Counts before = count(std::vector<proto::TelemetryWire>(from + 10, first.end()));
    CHECK(before.running >= 20);
    CHECK(before.equal == before.running);
    c.set_steering(-100, 100);
    auto done = c.wait_trial_done(6s);
    REQUIRE(done.has_value());
    CHECK(done->end_reason == uint8_t(proto::EndReason::completed));
    std::vector<proto::TelemetryWire> after = frames->take();
    // The first cycle (20 frames) may still show the switch; the rest is steered.
    REQUIRE(after.size() > 40);
    Counts settled = count(std::vector<proto::TelemetryWire>(after.begin() + 25, after.end()));
    CHECK(settled.running >= 100);
    CHECK(settled.equal < settled.running / 4);
    c.set_keepalive(false);
}

TEST_CASE("client: steering outside -100..100 is refused before sending, and the firmware names the field") {
    Emu emu;
    ClientOptions o;
    o.port = emu.path;
    Client c(o);
    c.connect();
    const uint64_t sent = c.stats().commands;
    CHECK_THROWS_AS(c.set_steering(101, 0), std::invalid_argument);
    CHECK_THROWS_AS(c.set_steering(0, -101), std::invalid_argument);
    CHECK(c.stats().commands == sent);
    try {
        c.command(proto::SteeringWire{0, -120});  // past the client's own check
        FAIL("the firmware accepted -120 %");
    } catch (const gl::link::NackError& e) {
        CHECK(e.code == proto::NackCode::bad_parameter);
        CHECK(e.param == 1);
        CHECK(std::string(e.what()) == "SET_STEERING refused: bad_parameter (right_pct)");
    }
}

TEST_CASE("client: LIMP ends a trial with TRIAL_DONE released and every pulse off, from a held pose too") {
    Emu emu;
    ClientOptions o;
    o.port = emu.path;
    Client c(o);
    c.connect();
    auto frames = std::make_shared<Frames>();
    c.on_telemetry([frames](const proto::TelemetryWire& t) { frames->add(t); });
    c.set_link_config(500, 20);
    c.set_gait(in_phase_gait());
    c.set_keepalive(true);
    c.start_trial(50, 1);
    REQUIRE(frames->wait_for(10, running));
    c.limp();
    auto done = c.wait_trial_done(1s);  // sent before the LIMP's ACK: here already
    REQUIRE(done.has_value());
    CHECK(done->end_reason == uint8_t(proto::EndReason::released));
    CHECK(c.status().state == uint8_t(proto::DeviceState::idle));
    frames->take();
    REQUIRE(frames->wait_for(5, any));
    for (const auto& t : frames->take()) {
        CHECK(t.state == uint8_t(proto::DeviceState::idle));
        for (int ch = 0; ch < 9; ++ch) CHECK(uint16_t(t.servo_us[ch]) == 0);
    }
    c.set_keepalive(false);

    // A held pose: LIMP releases it at once (one command, not two STOPs).
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        proto::hold_foot_x(p, leg) = 0;
        proto::hold_foot_y(p, leg) = -8000;
    }
    c.hold_pose(p);
    frames->take();
    REQUIRE(frames->wait_for(3, any));
    for (const auto& t : frames->take()) CHECK(uint16_t(t.servo_us[0]) != 0);
    c.limp();
    CHECK(c.status().state == uint8_t(proto::DeviceState::idle));
    frames->take();
    REQUIRE(frames->wait_for(3, any));
    for (const auto& t : frames->take())
        for (int ch = 0; ch < 9; ++ch) CHECK(uint16_t(t.servo_us[ch]) == 0);
}
