// Safety behaviour on the stepped clock: failsafe timing, hard servo limits under random
// commands, over-current fault, low battery, missing sensor; and a complete trial's energy.
#include <doctest/doctest.h>

#include <array>
#include <random>

#include "board_fixture.h"
#include "core/firmware.h"

using namespace gl;
using namespace gl::test;

namespace {
proto::TrialDoneWire trial_done(const Board& b, size_t from = 0) {
    auto d = b.of_type(proto::kTrialDone, from);
    REQUIRE(d.size() == 1);
    proto::TrialDoneWire t{};
    REQUIRE(proto::decode(d[0], t));
    return t;
}
}  // namespace

TEST_CASE("a complete trial runs 7 cycles and integrates charge and energy at the tick rate") {
    Board b;
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{7, 1})));
    size_t from = b.frames.size();
    // Keep the link alive as a host does (PING every 100 ms) for 7 T = 5530 ms and a bit.
    for (int i = 0; i < 60 && b.of_type(proto::kTrialDone, from).empty(); ++i) {
        b.cmd(proto::PingWire{});
        b.advance_ms(100);
    }
    proto::TrialDoneWire t = trial_done(b, from);
    CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::completed));
    CHECK(uint16_t(t.cycles_done) == 7);
    CHECK(uint32_t(t.duration_ms) >= 5530);
    CHECK(uint32_t(t.duration_ms) <= 5530 + 2 * kTickPeriodUs / 1000 + 10);
    // One current sample per 10 ms tick.
    CHECK(uint16_t(t.samples) >= 550);
    CHECK(uint16_t(t.samples) <= 556);
    CHECK(int32_t(t.charge_uas) > 0);
    CHECK(int32_t(t.energy_uj) > 0);
    // Energy ~ charge * bus voltage (4.5..5.1 V).
    double v = static_cast<double>(t.energy_uj) / t.charge_uas;
    CHECK(v > 4.5);
    CHECK(v < 5.1);
    CHECK(b.of_type(proto::kTelemetry, from).size() > 100);
    CHECK(b.board.servos().commanded_us(0) != 0);  // holds the standing pose afterwards
}

TEST_CASE("a trial moves the servos once per 20 ms servo frame, on the frame's tick") {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{5000, 0})));  // no keep-alive needed, no telemetry
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{2, 1})));
    auto widths = [&] {
        std::array<uint16_t, hal::kServoCount> w{};
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) w[ch] = b.board.servos().commanded_us(ch);
        return w;
    };
    auto last = widths();
    int frame_ticks = 0, frame_moves = 0, mid_moves = 0;
    for (int i = 0; i < 120; ++i) {
        const uint64_t ticks = b.board.ticks();
        b.advance_ms(10);
        REQUIRE(b.board.ticks() == ticks + 1);
        const bool frame = ticks % kTicksPerServoFrame == 0;  // the emulator's frames start at even ticks
        const auto w = widths();
        frame_ticks += frame;
        if (w != last) (frame ? frame_moves : mid_moves) += 1;
        last = w;
    }
    CHECK(mid_moves == 0);
    CHECK(frame_ticks == 60);
    CHECK(frame_moves >= 55);                       // the gait moves some servo at (almost) every frame
    REQUIRE(b.of_type(proto::kTrialDone).empty());  // all of it inside the trial (2 x 790 ms)
}

TEST_CASE("failsafe: host silence during a trial stops the robot within one tick of the timeout") {
    for (uint16_t timeout : {uint16_t{0}, uint16_t{200}}) {
        CAPTURE(timeout);
        Board b;
        if (timeout) REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{timeout, 50})));
        uint16_t expect = timeout ? timeout : kDefaultFailsafeMs;
        REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{100, 1})));
        uint64_t last_frame_us = b.board.now_us();  // the START_TRIAL reply came within 1 ms
        size_t from = b.frames.size();
        double stepped = 0;
        while (b.of_type(proto::kTrialDone, from).empty() && stepped < 2000) {
            b.advance_ms(1);
            stepped += 1;
        }
        proto::TrialDoneWire t = trial_done(b, from);
        CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::failsafe));
        double silent_ms = (b.board.now_us() - last_frame_us) / 1000.0;
        CHECK(silent_ms >= expect);
        CHECK(silent_ms <= expect + kTickPeriodUs / 1000.0 + 2);
        bool saw_event = false;
        for (auto& f : b.of_type(proto::kEvent, from)) {
            proto::EventWire e{};
            REQUIRE(proto::decode(f, e));
            saw_event = saw_event || e.code == static_cast<uint8_t>(proto::EventCode::failsafe);
        }
        CHECK(saw_event);
        // Safe pose: holding the standing pose (servos powered, not running).
        proto::StatusWire s{};
        REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
        CHECK(s.state == static_cast<uint8_t>(proto::DeviceState::holding_pose));
    }
}

TEST_CASE("no pulse ever leaves the calibrated limits, whatever the host sends") {
    Board b;
    // Narrow limits on every servo, then a storm of random commands, raw poses and bytes.
    const uint16_t lo = 1100, hi = 1900;
    for (uint8_t ch = 0; ch < 9; ++ch) REQUIRE(is_ack(b.cmd(proto::ServoCalWire{ch, 1500, 1, 6366, 0, lo, hi})));
    uint64_t pulses = 0, violations = 0;
    b.board.servos().on_command([&](uint64_t, uint8_t, uint16_t w) {
        ++pulses;
        if (w != 0 && (w < lo || w > hi)) ++violations;
    });
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> any16(-32768, 32767), pick(0, 6);
    for (int i = 0; i < 400; ++i) {
        switch (pick(rng)) {
        case 0: {  // raw servo angles anywhere in +-327 deg
            proto::HoldPoseWire p{};
            p.mode = proto::kHoldServoAngles;
            for (uint8_t ch = 0; ch < 9; ++ch) p.value[ch] = static_cast<int16_t>(any16(rng));
            b.cmd(p);
            break;
        }
        case 1: {  // random foot targets
            proto::HoldPoseWire p{};
            p.mode = proto::kHoldFootTargets;
            for (uint8_t ch = 0; ch < 9; ++ch) p.value[ch] = static_cast<int16_t>(any16(rng) / 2);
            b.cmd(p);
            break;
        }
        case 2: {  // random gait, then a trial
            proto::GaitWire g{};
            g.period_ms = static_cast<uint16_t>(100 + rng() % 1000);
            for (int k = 0; k < 5; ++k) {
                g.phase[k] = static_cast<uint16_t>(rng() % 10000);
                g.duty[k] = static_cast<uint16_t>(rng() % 10001);
            }
            g.stride_cmm = static_cast<uint16_t>(rng() % 6001);
            b.cmd(g);
            b.cmd(proto::StartTrialWire{static_cast<uint16_t>(1 + rng() % 3), static_cast<int8_t>(rng() % 2 ? 1 : -1)});
            break;
        }
        case 3: {  // calibrations with out-of-range limits must be refused
            proto::ServoCalWire c{static_cast<uint8_t>(rng() % 9),
                                  static_cast<uint16_t>(rng() % 3000),
                                  1,
                                  static_cast<uint16_t>(rng()),
                                  static_cast<int16_t>(any16(rng)),
                                  static_cast<uint16_t>(rng() % 500),
                                  static_cast<uint16_t>(2501 + rng() % 1000)};
            CHECK(b.cmd(c).type == proto::kNack);
            break;
        }
        case 4: {  // random bytes on the line
            std::vector<uint8_t> junk(rng() % 64);
            for (auto& x : junk) x = static_cast<uint8_t>(rng());
            b.board.host_link()->host_write(junk);
            break;
        }
        case 5: b.cmd_empty(proto::kStop); break;
        default: b.cmd(proto::PingWire{}); break;
        }
        b.advance_ms(static_cast<double>(rng() % 60));
    }
    CHECK(pulses > 1000);
    CHECK(violations == 0);
}

TEST_CASE("over-current faults the board: servos off until CLEAR_FAULT") {
    Board b;
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{50, 1})));
    size_t from = b.frames.size();
    b.board.ina219().set_current_source([](uint64_t) { return 3200.0f; });
    // A short surge (the inrush of a pose change) is tolerated...
    for (int i = 0; i < kOverCurrentTicks / 2; ++i) {
        b.cmd(proto::PingWire{});
        b.advance_ms(10);
    }
    CHECK(b.of_type(proto::kTrialDone, from).empty());
    // ...a sustained one is not.
    for (int i = 0; i < kOverCurrentTicks; ++i) {
        b.cmd(proto::PingWire{});
        b.advance_ms(10);
    }
    proto::TrialDoneWire t = trial_done(b, from);
    CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::over_current));
    for (uint8_t ch = 0; ch < 9; ++ch) CHECK(b.board.servos().commanded_us(ch) == 0);
    proto::StatusWire s{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
    CHECK(s.state == static_cast<uint8_t>(proto::DeviceState::fault));
    CHECK(s.fault_event == static_cast<uint8_t>(proto::EventCode::over_current));
    CHECK(nack_of(b.cmd(proto::StartTrialWire{7, 1})).code == static_cast<uint8_t>(proto::NackCode::fault_active));
    b.board.ina219().set_current_source([](uint64_t) { return 200.0f; });
    REQUIRE(is_ack(b.cmd_empty(proto::kClearFault)));
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
    CHECK(s.state == static_cast<uint8_t>(proto::DeviceState::idle));
}

TEST_CASE("low battery ends the trial, and a missing sensor ends it as sensor_missing") {
    {
        Board b;
        REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{50, 1})));
        size_t from = b.frames.size();
        b.board.ina219().set_supply_v(4.0f);
        for (int i = 0; i < 40; ++i) {
            b.cmd(proto::PingWire{});
            b.advance_ms(10);
        }
        CHECK(trial_done(b, from).end_reason == static_cast<uint8_t>(proto::EndReason::low_battery));
    }
    {
        emu::EmulatorOptions o;
        o.ina219_present = false;
        Board b(o);
        proto::HelloBody h{};
        REQUIRE(proto::decode(b.of_type(proto::kHello)[0], h));
        CHECK((h.flags & proto::kHelloFlagCurrentSensorOk) == 0);
        REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{7, 1})));
        size_t from = b.frames.size();
        b.advance_ms(30);
        CHECK(trial_done(b, from).end_reason == static_cast<uint8_t>(proto::EndReason::sensor_missing));
    }
}
