// The gaitlab-emu program (stepped clock, behind its pty) against docs/protocol.md: a resent
// command is not executed twice, a reused seq with another body is executed, HOLD_POSE refuses
// what it would clamp naming the field, STOP ends a trial into the standing pose and releases a
// held pose; the document's state table walked (three of its four columns), SET_LINK_CONFIG's
// ranges and the default telemetry period. Everything is observed as a client sees it: replies,
// GET_STATUS and TELEMETRY.
#include <doctest/doctest.h>

#include <cstring>
#include <functional>

#include "core/defaults.h"
#include "emu_port.h"
#include "emu_process.h"
#include "frame_helpers.h"
#include "protocol_doc.h"
#include "pty_helpers.h"
#include "stepped_host.h"

using namespace gl;
using namespace gl::proto::testing;
using emu_test::EmuProcess;

namespace {

constexpr uint8_t kIdle = static_cast<uint8_t>(proto::DeviceState::idle);
constexpr uint8_t kHolding = static_cast<uint8_t>(proto::DeviceState::holding_pose);
constexpr uint8_t kRunning = static_cast<uint8_t>(proto::DeviceState::running_trial);

// One gaitlab-emu --stepped process and a client on its pty. Board time moves only while the
// client waits (5 ms steps), so nothing here depends on the wall clock.
struct Emu {
    EmuProcess emu{{"--stepped"}};
    int fd = -1;
    emu_test::SteppedHost c;

    Emu()
        : c([this](const std::vector<uint8_t>& b) { emu_test::write_all(fd, b); },
            [this] { return emu_test::read_available(fd, 20); }, [this](uint64_t us) { emu.step(us); }) {
        fd = emu_test::open_emu_port(emu);
        REQUIRE(c.wait_type(proto::kHello, 200000));
        // No failsafe to race and no telemetry until a test asks for it.
        REQUIRE(is_ack(send(encoded(proto::LinkConfigWire{10000, 0}), 1)));
    }
    ~Emu() {
        if (fd >= 0) ::close(fd);
        emu.stop();
    }

    // f with this seq, sent, and its ACK or NACK.
    proto::Frame send(proto::Frame f, uint8_t seq) {
        f.seq = seq;
        proto::Frame reply{};
        REQUIRE_MESSAGE(c.command(f, &reply, 2000000),
                        "no reply to " << proto::type_name(f.type) << " seq " << int(seq));
        return reply;
    }
    proto::StatusWire status(uint8_t seq) {
        proto::StatusWire s{};
        REQUIRE(proto::decode_ack(send(empty(proto::kGetStatus), seq), s));
        return s;
    }
    // The next TELEMETRY frame that satisfies pred (board time moves while waiting).
    proto::TelemetryWire telemetry(const std::function<bool(const proto::TelemetryWire&)>& pred,
                                   uint64_t max_us = 3000000) {
        proto::TelemetryWire got{};
        const bool ok = c.wait_for(
            [&](const proto::Frame& f) {
                proto::TelemetryWire t{};
                if (f.type != proto::kTelemetry || !proto::decode(f, t) || !pred(t)) return false;
                got = t;
                return true;
            },
            max_us);
        REQUIRE_MESSAGE(ok, "no such TELEMETRY within " << max_us / 1000 << " ms of board time");
        return got;
    }
};

bool all_off(const proto::TelemetryWire& t) {
    for (uint16_t w : t.servo_us)
        if (w != 0) return false;
    return true;
}
bool all_on(const proto::TelemetryWire& t) {
    for (uint16_t w : t.servo_us)
        if (w == 0) return false;
    return true;
}

}  // namespace

TEST_CASE("gaitlab-emu: a resent STOP is answered again and not executed, the next STOP releases the servos") {
    Emu e;
    REQUIRE(is_ack(e.send(encoded(gl::proto::paper_active_gait_wire()), 2)));
    REQUIRE(is_ack(e.send(encoded(proto::StartTrialWire{20, 1}), 3)));
    e.c.step(300000);
    const proto::Frame stop = empty(proto::kStop);
    e.c.frames().clear();
    const proto::Frame first = e.send(stop, 4);
    REQUIRE(is_ack(first));
    // TRIAL_DONE goes out before the STOP's ACK.
    int done = 0;
    for (const proto::Frame& f : e.c.frames()) {
        proto::TrialDoneWire t{};
        if (f.type != proto::kTrialDone) continue;
        ++done;
        REQUIRE(proto::decode(f, t));
        CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::stopped_by_host));
    }
    CHECK(done == 1);
    // The retransmission: the same bytes back, and still standing (executed, it would release).
    CHECK(same_frame(e.send(stop, 4), first));
    CHECK(e.status(5).state == kHolding);
    REQUIRE(is_ack(e.send(encoded(proto::LinkConfigWire{10000, 50}), 6)));
    const proto::TelemetryWire standing =
        e.telemetry([](const proto::TelemetryWire& w) { return w.state == kHolding; });
    CHECK(all_on(standing));
    // A new STOP: idle, every pulse off.
    REQUIRE(is_ack(e.send(stop, 7)));
    CHECK(e.status(8).state == kIdle);
    CHECK(all_off(e.telemetry([](const proto::TelemetryWire& w) { return w.state == kIdle; })));
}

TEST_CASE("gaitlab-emu: HOLD_POSE accepts a pulse at a limit, refuses one past it naming the field") {
    Emu e;
    REQUIRE(is_ack(e.send(encoded(proto::LinkConfigWire{10000, 50}), 2)));
    // The back servo: 81.04 deg is 2400 us (its max) exactly, 81.05 deg 2401 us.
    REQUIRE(is_ack(e.send(encoded(standing_angles(8104)), 3)));
    const proto::TelemetryWire at_limit =
        e.telemetry([](const proto::TelemetryWire& w) { return w.servo_us[8] == 2400; });
    CHECK(at_limit.state == kHolding);
    uint8_t seq = 4;
    for (int16_t v : {int16_t{8105}, int16_t{20000}, int16_t{-8105}}) {
        CAPTURE(v);
        const proto::Frame r = e.send(encoded(standing_angles(v)), seq++);
        REQUIRE(r.type == proto::kNack);
        proto::NackWire n{};
        REQUIRE(proto::decode(r, n));
        CHECK(n.code == static_cast<uint8_t>(proto::NackCode::bad_parameter));
        CHECK(n.param_index == 9);  // value[8]
    }
    // Leg 2's foot 200 mm down: unreachable, named by its x field.
    proto::HoldPoseWire feet{};
    feet.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) proto::hold_foot_y(feet, leg) = -8000;
    proto::hold_foot_y(feet, 2) = -20000;
    proto::NackWire n{};
    REQUIRE(proto::decode(e.send(encoded(feet), seq++), n));
    CHECK(n.code == static_cast<uint8_t>(proto::NackCode::unreachable));
    CHECK(n.param_index == 5);
    // Nothing of the refused poses reached the servos: the back still at 2400 us.
    CHECK(e.telemetry([](const proto::TelemetryWire&) { return true; }).servo_us[8] == 2400);
    // STOP from the held pose: idle, every pulse off.
    REQUIRE(is_ack(e.send(empty(proto::kStop), seq++)));
    CHECK(all_off(e.telemetry([](const proto::TelemetryWire& w) { return w.state == kIdle; })));
}

TEST_CASE("gaitlab-emu: a command that reuses the seq with another body is executed") {
    Emu e;
    REQUIRE(is_ack(e.send(encoded(proto::LinkConfigWire{10000, 50}), 2)));
    // HOLD_POSE seq 9 with the back at 0, then (a restarted host) seq 9 with the back at 10 deg:
    // 1500 us, then 1500 + round(0.17453 rad x 636.6 us/rad) = 1611 us.
    REQUIRE(is_ack(e.send(encoded(standing_angles(0)), 9)));
    e.telemetry([](const proto::TelemetryWire& w) { return w.servo_us[8] == 1500; });
    REQUIRE(is_ack(e.send(encoded(standing_angles(1000)), 9)));
    e.telemetry([](const proto::TelemetryWire& w) { return w.servo_us[8] == 1611; });
    // PING seq 10 twice with other echo bytes: the second echo is the new body.
    proto::PingWire p{};
    p.len = 1;
    p.echo[0] = 0x11;
    REQUIRE(is_ack(e.send(encoded(p), 10)));
    p.len = 2;
    p.echo[0] = 0x22;
    p.echo[1] = 0x33;
    proto::PingAckWire a{};
    REQUIRE(proto::decode_ack(e.send(encoded(p), 10), a));
    CHECK(a.len == 2);
    CHECK(a.echo[0] == 0x22);
    CHECK(a.echo[1] == 0x33);
}

namespace {

proto::HoldPoseWire standing_feet() {
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) proto::hold_foot_y(p, leg) = -8000;
    return p;
}

// A command of type t that is ACKed where the state lets it run (a gait set, a result present).
proto::Frame valid_command(uint8_t t) {
    FirmwareConfig cfg{};
    default_firmware_config(cfg);
    switch (t) {
    case proto::kPing: return encoded(proto::PingWire{});
    case proto::kSetGait: return encoded(gl::proto::paper_active_gait_wire());
    case proto::kSetServoCal: return encoded(cfg.servo[3]);
    case proto::kGetServoCal: return encoded(proto::ServoIndexWire{3});
    case proto::kSetGeometry: return encoded(cfg.geometry);
    case proto::kSetLinkConfig: return encoded(proto::LinkConfigWire{10000, 0});
    case proto::kHoldPose: return encoded(standing_feet());
    case proto::kStartTrial: return encoded(proto::StartTrialWire{1, 1});
    case proto::kSetSteering: return encoded(proto::SteeringWire{100, 40});
    default: return empty(t);
    }
}

}  // namespace

TEST_CASE("gaitlab-emu: the idle, holding_pose and running_trial columns of docs/protocol.md's state table") {
    // (The fault column needs a current the program cannot be told to draw: the firmware suite
    // walks it on the emulated board.)
    const std::vector<test::StateRule> rules = test::read_state_table();
    REQUIRE(rules.size() == proto::kCommandCount + 1);
    Emu e;
    uint8_t seq = 2;
    REQUIRE(is_ack(e.send(encoded(gl::proto::paper_active_gait_wire()), seq++)));
    REQUIRE(is_ack(e.send(encoded(proto::StartTrialWire{1, 1}), seq++)));
    REQUIRE(e.c.wait_type(proto::kTrialDone, 2000000));  // a result to fetch, the robot standing
    const auto enter = [&](uint8_t s) {
        uint8_t now = e.status(seq++).state;
        if (now == kRunning || (s == kIdle && now == kHolding)) {
            REQUIRE(is_ack(e.send(empty(proto::kStop), seq++)));
            now = e.status(seq++).state;
        }
        if (s == kIdle && now == kHolding) REQUIRE(is_ack(e.send(empty(proto::kStop), seq++)));
        if (s == kHolding && now != kHolding) REQUIRE(is_ack(e.send(encoded(standing_feet()), seq++)));
        if (s == kRunning) REQUIRE(is_ack(e.send(encoded(proto::StartTrialWire{50, 1}), seq++)));
        REQUIRE(e.status(seq++).state == s);
    };
    for (uint8_t s : {kIdle, kHolding, kRunning}) {
        for (const test::StateRule& r : rules) {
            if (r.without_gait) continue;  // the board has a gait here (the firmware suite checks that row)
            CAPTURE(proto::state_name(s));
            CAPTURE(proto::type_name(r.type));
            enter(s);
            const proto::Frame reply = e.send(valid_command(r.type), seq++);
            if (!r.refused[s]) {
                CHECK(is_ack(reply));
                continue;
            }
            REQUIRE(reply.type == proto::kNack);
            proto::NackWire n{};
            REQUIRE(proto::decode(reply, n));
            CHECK(n.code == *r.refused[s]);
            CHECK(n.param_index == proto::kParamNone);
            CHECK(e.status(seq++).state == s);
        }
    }
}

TEST_CASE("gaitlab-emu: SET_LINK_CONFIG names the bad field, telemetry every 50 ms from boot, GET_GAIT no_result") {
    EmuProcess emu({"--stepped"});
    const int fd = emu_test::open_emu_port(emu);
    emu_test::SteppedHost c = emu_test::stepped_host(emu, fd);
    // The first second of board time: the default period.
    std::vector<uint32_t> t_ms;
    REQUIRE(c.wait_for(
        [&](const proto::Frame& f) {
            proto::TelemetryWire t{};
            if (f.type != proto::kTelemetry || !proto::decode(f, t)) return false;
            t_ms.push_back(t.t_ms);
            return t.t_ms >= 1000;
        },
        1500000));
    CHECK(t_ms.size() == 20);  // 50, 100, ..., 1000 ms
    for (size_t i = 1; i < t_ms.size(); ++i) CHECK(t_ms[i] - t_ms[i - 1] == 50);
    proto::Frame r;
    struct Case {
        uint16_t failsafe, telemetry;
        uint8_t param;
    };
    uint8_t seq = 1;
    for (const Case& k : {Case{49, 50, 0}, Case{10001, 50, 0}, Case{500, 9, 1}, Case{500, 10001, 1}}) {
        CAPTURE(k.failsafe);
        CAPTURE(k.telemetry);
        proto::Frame f = encoded(proto::LinkConfigWire{k.failsafe, k.telemetry});
        f.seq = seq++;
        REQUIRE(c.command(f, &r, 2000000));
        proto::NackWire n{};
        REQUIRE(proto::decode(r, n));
        CHECK(n.code == static_cast<uint8_t>(proto::NackCode::bad_parameter));
        CHECK(n.param_index == k.param);
    }
    proto::Frame g = empty(proto::kGetGait);
    g.seq = seq++;
    REQUIRE(c.command(g, &r, 2000000));
    proto::NackWire n{};
    REQUIRE(proto::decode(r, n));
    CHECK(n.code == static_cast<uint8_t>(proto::NackCode::no_result));
    ::close(fd);
    emu.stop();
}
