// HOLD_POSE refuses what it would have to clamp, naming the HoldPoseWire field, and STOP's
// effect in every state (docs/protocol.md sections 3.4 and 5, HoldPoseWire).
#include <doctest/doctest.h>

#include <array>
#include <cstdint>
#include <cstdlib>

#include "board_fixture.h"
#include "core/firmware.h"

using namespace gl;
using namespace gl::test;

namespace {

constexpr uint8_t kIdle = static_cast<uint8_t>(proto::DeviceState::idle);
constexpr uint8_t kHolding = static_cast<uint8_t>(proto::DeviceState::holding_pose);
constexpr uint8_t kFault = static_cast<uint8_t>(proto::DeviceState::fault);
constexpr uint8_t kBadParameter = static_cast<uint8_t>(proto::NackCode::bad_parameter);
constexpr uint8_t kUnreachable = static_cast<uint8_t>(proto::NackCode::unreachable);

// The default calibration (core/defaults.cpp): centre 1500, direction +1, 636.6 us/rad, limits
// 600..2400; the zeros are the standing pose's joint angles.
constexpr int16_t kFrontZero = -4634, kRearZero = -13366;
int16_t zero_of(uint8_t ch) { return ch == 8 ? int16_t{0} : (ch & 1) ? kRearZero : kFrontZero; }

// docs/protocol.md's integer servo map, written from the doc (not the firmware's code).
int64_t doc_q16(int64_t cdeg) {
    const int64_t v = ((((cdeg < 0 ? -cdeg : cdeg) * 47975245) >> 21) + 1) >> 1;
    return cdeg < 0 ? -v : v;
}
int64_t doc_pulse(int64_t cdeg, const proto::ServoCalWire& c) {
    const int64_t d = doc_q16(cdeg) - doc_q16(c.zero_cdeg);
    const int64_t off = ((d < 0 ? -d : d) * c.scale_dus_per_rad + 327680) / 655360;
    return ((d < 0) != (c.direction < 0)) ? c.centre_us - off : c.centre_us + off;
}

proto::HoldPoseWire angles_at_zero() {
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldServoAngles;
    for (uint8_t ch = 0; ch < 9; ++ch) p.value[ch] = zero_of(ch);
    return p;
}

uint8_t state(Board& b) {
    proto::StatusWire s{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
    return s.state;
}

std::array<uint16_t, 9> pulses(Board& b) {
    std::array<uint16_t, 9> p{};
    for (uint8_t ch = 0; ch < 9; ++ch) p[ch] = b.board.servos().commanded_us(ch);
    return p;
}

void expect_nack(Board& b, const proto::HoldPoseWire& p, uint8_t code, uint8_t param) {
    const proto::Frame r = b.cmd(p);
    REQUIRE(r.type == proto::kNack);
    const proto::NackWire n = nack_of(r);
    CHECK(n.acked_type == proto::kHoldPose);
    CHECK(n.code == code);
    CHECK(n.param_index == param);
}

}  // namespace

TEST_CASE("HOLD_POSE mode 1 accepts an angle whose pulse is at a limit and refuses one past it") {
    Board b;
    proto::ServoCalWire cal{};
    REQUIRE(proto::decode_ack(b.cmd(proto::ServoIndexWire{8}), cal));
    // The back servo (zero 0): 81.04 deg is 2400 us exactly, 81.05 deg 2401 us (hand-computed
    // from the doc's formula, and that formula agrees).
    CHECK(doc_pulse(8104, cal) == 2400);
    CHECK(doc_pulse(8105, cal) == 2401);
    CHECK(doc_pulse(-8104, cal) == 600);
    CHECK(doc_pulse(-8105, cal) == 599);
    for (uint8_t ch = 0; ch < 9; ++ch) {
        CAPTURE(int(ch));
        REQUIRE(proto::decode_ack(b.cmd(proto::ServoIndexWire{ch}), cal));
        // The last angle (0.01 deg) on each side whose pulse is still within the limits.
        int32_t hi = zero_of(ch), lo = zero_of(ch);
        while (doc_pulse(hi + 1, cal) <= cal.max_us) ++hi;
        while (doc_pulse(lo - 1, cal) >= cal.min_us) --lo;
        REQUIRE(hi < 32767);
        REQUIRE(lo > -32768);
        proto::HoldPoseWire p = angles_at_zero();
        p.value[ch] = static_cast<int16_t>(hi);
        REQUIRE(is_ack(b.cmd(p)));
        b.advance_ms(1500);                                                // the slew limiter gets there
        CHECK(b.board.servos().commanded_us(ch) == uint16_t(cal.max_us));  // there, not clamped to it
        p.value[ch] = static_cast<int16_t>(hi + 1);
        expect_nack(b, p, kBadParameter, static_cast<uint8_t>(1 + ch));
        p.value[ch] = static_cast<int16_t>(lo);
        REQUIRE(is_ack(b.cmd(p)));
        b.advance_ms(3000);
        CHECK(b.board.servos().commanded_us(ch) == uint16_t(cal.min_us));
        p.value[ch] = static_cast<int16_t>(lo - 1);
        expect_nack(b, p, kBadParameter, static_cast<uint8_t>(1 + ch));
    }
    // The 200 deg back bend that used to be clamped, and a bad mode.
    proto::HoldPoseWire p = angles_at_zero();
    p.value[8] = 20000;
    expect_nack(b, p, kBadParameter, 9);
    p = angles_at_zero();
    p.mode = 2;
    expect_nack(b, p, kBadParameter, 0);
}

TEST_CASE("HOLD_POSE mode 0 names a leg by its x field, for an unreachable foot and for a servo out of its limits") {
    Board b;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        CAPTURE(int(leg));
        proto::HoldPoseWire p = standing_feet();
        proto::hold_foot_y(p, leg) = -20000;  // 200 mm down: out of reach
        expect_nack(b, p, kUnreachable, static_cast<uint8_t>(1 + 2 * leg));
    }
    // The back bend, in 0.01 deg in this mode too.
    proto::HoldPoseWire p = standing_feet();
    proto::hold_back(p) = 20000;
    expect_nack(b, p, kBadParameter, 9);
    // The first offending field is named: leg 0 unreachable before the back.
    proto::hold_foot_y(p, 0) = -20000;
    expect_nack(b, p, kUnreachable, 1);

    // Leg 1's front (channel 2) and then its rear (channel 3) narrowed to 1450..1550 us around
    // the standing pose: standing is accepted, 10 mm forward is reachable but beyond the limits.
    for (uint8_t ch : {uint8_t{2}, uint8_t{3}}) {
        CAPTURE(int(ch));
        Board n;
        proto::ServoCalWire cal{};
        REQUIRE(proto::decode_ack(n.cmd(proto::ServoIndexWire{ch}), cal));
        cal.min_us = 1450;
        cal.max_us = 1550;
        REQUIRE(is_ack(n.cmd(cal)));
        REQUIRE(is_ack(n.cmd(standing_feet())));
        proto::HoldPoseWire forward = standing_feet();
        proto::hold_foot_x(forward, 1) = 1000;
        expect_nack(n, forward, kBadParameter, 3);  // leg 1's x field
        // The same 10 mm on leg 0 (wide limits) is fine.
        forward = standing_feet();
        proto::hold_foot_x(forward, 0) = 1000;
        CHECK(is_ack(n.cmd(forward)));
    }
}

TEST_CASE("a refused HOLD_POSE changes nothing: the pose held before is still held") {
    Board b;
    proto::HoldPoseWire p = standing_feet();
    for (uint8_t leg = 0; leg < 4; ++leg) proto::hold_foot_x(p, leg) = 500;
    REQUIRE(is_ack(b.cmd(p)));
    b.advance_ms(1000);
    const auto held = pulses(b);
    for (uint16_t w : held) REQUIRE(w != 0);
    // Reachable legs 0..2 far from the held pose, then a leg 3 out of reach: the whole pose is
    // refused, legs 0..2 do not move either.
    proto::HoldPoseWire bad = standing_feet();
    for (uint8_t leg = 0; leg < 3; ++leg) proto::hold_foot_x(bad, leg) = -1500;
    proto::hold_foot_y(bad, 3) = -20000;
    expect_nack(b, bad, kUnreachable, 7);
    proto::HoldPoseWire bad_angles = angles_at_zero();
    bad_angles.value[5] = 30000;
    expect_nack(b, bad_angles, kBadParameter, 6);
    b.advance_ms(1000);
    CHECK(pulses(b) == held);
    CHECK(state(b) == kHolding);
    // From idle, a refused pose leaves the servos off.
    Board idle;
    expect_nack(idle, bad, kUnreachable, 7);
    idle.advance_ms(200);
    CHECK(state(idle) == kIdle);
    for (uint16_t w : pulses(idle)) CHECK(w == 0);
}

TEST_CASE("STOP ends a trial into the standing pose, a second STOP releases the servos") {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{5000, 50})));
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
    b.advance_ms(1000);
    const size_t from = b.frames.size();
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    auto done = b.of_type(proto::kTrialDone, from);
    REQUIRE(done.size() == 1);
    proto::TrialDoneWire t{};
    REQUIRE(proto::decode(done[0], t));
    CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::stopped_by_host));
    CHECK(state(b) == kHolding);
    // The safe pose: every foot at (x_offset, -stance_height), the back flat, which the default
    // calibration maps to its centres (its zeros are that pose's joint angles).
    b.advance_ms(1500);
    for (uint8_t ch = 0; ch < 9; ++ch) {
        CAPTURE(int(ch));
        CHECK(std::abs(int(b.board.servos().commanded_us(ch)) - 1500) <= 1);
    }
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    CHECK(state(b) == kIdle);
    for (uint16_t w : pulses(b)) CHECK(w == 0);
    // Telemetry reports them off too.
    const size_t tel_from = b.frames.size();
    b.advance_ms(100);
    auto tel = b.of_type(proto::kTelemetry, tel_from);
    REQUIRE(!tel.empty());
    proto::TelemetryWire tw{};
    REQUIRE(proto::decode(tel.back(), tw));
    CHECK(tw.state == kIdle);
    for (uint8_t ch = 0; ch < 9; ++ch) CHECK(uint16_t(tw.servo_us[ch]) == 0);
}

TEST_CASE("STOP releases a HOLD_POSE, changes nothing in idle, and leaves a fault as it is") {
    Board b;
    REQUIRE(is_ack(b.cmd(standing_feet())));
    b.advance_ms(200);
    for (uint16_t w : pulses(b)) REQUIRE(w != 0);
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    CHECK(state(b) == kIdle);
    b.advance_ms(100);
    for (uint16_t w : pulses(b)) CHECK(w == 0);
    // Idle: ACKed, nothing happens (no TRIAL_DONE, still idle, still limp).
    const size_t from = b.frames.size();
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    b.advance_ms(100);
    CHECK(state(b) == kIdle);
    CHECK(b.of_type(proto::kTrialDone, from).empty());
    // Fault: ACKed, still in fault, servos off.
    REQUIRE(is_ack(b.cmd(standing_feet())));
    b.board.ina219().set_current_source([](uint64_t) { return 3200.0f; });
    b.advance_ms(300);
    REQUIRE(state(b) == kFault);
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    CHECK(state(b) == kFault);
    for (uint16_t w : pulses(b)) CHECK(w == 0);
}
