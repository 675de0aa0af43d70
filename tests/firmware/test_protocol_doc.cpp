// What docs/protocol.md states about the device, checked on the firmware: the command x state
// table (read from the document), SET_LINK_CONFIG's ranges and defaults, the EVENT table,
// GET_GAIT's no_result, the trial's duration and result, CLEAR_FAULT.
#include <doctest/doctest.h>

#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include "board_fixture.h"
#include "core/config_store.h"
#include "core/defaults.h"
#include "core/firmware.h"
#include "protocol/crc16.h"
#include "protocol_doc.h"

using namespace gl;
using namespace gl::test;

namespace {

using State = proto::DeviceState;
constexpr uint8_t u8(State s) { return static_cast<uint8_t>(s); }
constexpr uint8_t u8(proto::NackCode c) { return static_cast<uint8_t>(c); }
constexpr uint8_t u8(proto::EventCode c) { return static_cast<uint8_t>(c); }

proto::StatusWire status(Board& b) {
    proto::StatusWire s{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
    return s;
}

void wait_trial_done(Board& b, size_t from, double max_ms = 3000) {
    for (double t = 0; t < max_ms && b.of_type(proto::kTrialDone, from).empty(); t += 10) b.advance_ms(10);
    REQUIRE(b.of_type(proto::kTrialDone, from).size() == 1);
}

void over_current(Board& b) {
    b.board.ina219().set_current_source([](uint64_t) { return 3200.0f; });
    b.advance_ms(300);
    b.board.ina219().set_current_source([](uint64_t) { return 200.0f; });
}

// A board in state s. With a gait: a valid gait and the result of a finished 1-cycle trial.
std::unique_ptr<Board> board_in(State s, bool with_gait) {
    auto b = std::make_unique<Board>();
    REQUIRE(is_ack(b->cmd(proto::LinkConfigWire{10000, 0})));  // no failsafe, no telemetry here
    if (with_gait) {
        REQUIRE(is_ack(b->cmd(gl::proto::paper_active_gait_wire())));
        const size_t from = b->frames.size();
        REQUIRE(is_ack(b->cmd(proto::StartTrialWire{1, 1})));
        wait_trial_done(*b, from);  // holding the safe pose
    } else {
        REQUIRE(is_ack(b->cmd(standing_feet())));
    }
    switch (s) {
    case State::idle: REQUIRE(is_ack(b->cmd_empty(proto::kStop))); break;
    case State::holding_pose: break;
    case State::running_trial: REQUIRE(is_ack(b->cmd(proto::StartTrialWire{50, 1}))); break;
    case State::fault: over_current(*b); break;
    }
    REQUIRE(status(*b).state == u8(s));
    return b;
}

// A command of type t that, where the state lets it run, is ACKed.
proto::Frame valid_command(uint8_t t) {
    FirmwareConfig cfg{};
    default_firmware_config(cfg);
    proto::Frame f{};
    switch (t) {
    case proto::kPing: REQUIRE(proto::encode(proto::PingWire{}, f, 0)); break;
    case proto::kSetGait: REQUIRE(proto::encode(gl::proto::paper_active_gait_wire(), f, 0)); break;
    case proto::kSetServoCal: REQUIRE(proto::encode(cfg.servo[3], f, 0)); break;
    case proto::kGetServoCal: REQUIRE(proto::encode(proto::ServoIndexWire{3}, f, 0)); break;
    case proto::kSetGeometry: REQUIRE(proto::encode(cfg.geometry, f, 0)); break;
    case proto::kSetLinkConfig: REQUIRE(proto::encode(proto::LinkConfigWire{10000, 0}, f, 0)); break;
    case proto::kHoldPose: REQUIRE(proto::encode(standing_feet(), f, 0)); break;
    case proto::kStartTrial: REQUIRE(proto::encode(proto::StartTrialWire{1, 1}, f, 0)); break;
    case proto::kSetSteering: REQUIRE(proto::encode(proto::SteeringWire{100, 40}, f, 0)); break;
    default: REQUIRE(proto::encode_empty(t, f, 0)); break;
    }
    return f;
}

std::vector<proto::EventWire> events(const Board& b, size_t from = 0) {
    std::vector<proto::EventWire> v;
    for (const proto::Frame& f : b.of_type(proto::kEvent, from)) {
        proto::EventWire e{};
        REQUIRE(proto::decode(f, e));
        v.push_back(e);
    }
    return v;
}

std::optional<proto::EventWire> find_event(const std::vector<proto::EventWire>& v, proto::EventCode c) {
    for (const auto& e : v)
        if (e.code == u8(c)) return e;
    return std::nullopt;
}

}  // namespace

TEST_CASE("every command in every state gets what docs/protocol.md's state table says") {
    const std::vector<StateRule> rules = read_state_table();
    // Every command once, and START_TRIAL once more without a gait.
    REQUIRE(rules.size() == proto::kCommandCount + 1);
    for (uint8_t t : proto::kCommandTypes) {
        int n = 0;
        for (const StateRule& r : rules) n += r.type == t && !r.without_gait;
        CHECK_MESSAGE(n == 1, proto::type_name(t) << " is in the table " << n << " times");
    }
    for (const StateRule& r : rules) {
        for (uint8_t s = 0; s < 4; ++s) {
            const State st = static_cast<State>(s);
            if (r.without_gait && st == State::running_trial) continue;  // a trial always has a gait
            CAPTURE(proto::type_name(r.type));
            CAPTURE(r.without_gait);
            CAPTURE(proto::state_name(s));
            auto b = board_in(st, !r.without_gait);
            const proto::Frame reply = b->request(valid_command(r.type));
            if (!r.refused[s]) {
                CHECK_MESSAGE(is_ack(reply),
                              "NACK " << (reply.type == proto::kNack ? proto::nack_name(reply.payload[1]) : ""));
                continue;
            }
            REQUIRE(reply.type == proto::kNack);
            const proto::NackWire n = nack_of(reply);
            CHECK(n.acked_type == r.type);
            CHECK(n.code == *r.refused[s]);
            CHECK(n.param_index == proto::kParamNone);
            CHECK(status(*b).state == s);  // a refused command changes no state
        }
    }
}

TEST_CASE("SET_LINK_CONFIG: failsafe 0 (500) or 50..10000 ms, telemetry 0 (off) or 10..10000 ms, 50 ms from boot") {
    Board b;
    struct Case {
        uint16_t failsafe, telemetry;
        uint8_t param;  // 0xFF: accepted
    };
    const Case cases[] = {{0, 0, 0xFF},    {49, 50, 0}, {50, 50, 0xFF},  {10000, 50, 0xFF},
                          {10001, 50, 0},  {500, 9, 1}, {500, 10, 0xFF}, {500, 10000, 0xFF},
                          {500, 10001, 1}, {49, 9, 0}};  // both bad: the failsafe is checked first
    for (const Case& c : cases) {
        CAPTURE(c.failsafe);
        CAPTURE(c.telemetry);
        const proto::Frame r = b.cmd(proto::LinkConfigWire{c.failsafe, c.telemetry});
        if (c.param == 0xFF) {
            CHECK(is_ack(r));
        } else {
            REQUIRE(r.type == proto::kNack);
            CHECK(nack_of(r).code == u8(proto::NackCode::bad_parameter));
            CHECK(nack_of(r).param_index == c.param);
        }
    }
    // From boot: a frame every 50 ms, one period apart.
    Board fresh;
    fresh.advance_ms(1000);
    auto tel = fresh.of_type(proto::kTelemetry);
    CHECK(tel.size() >= 19);
    CHECK(tel.size() <= 21);
    uint32_t last = 0;
    for (size_t i = 0; i < tel.size(); ++i) {
        proto::TelemetryWire w{};
        REQUIRE(proto::decode(tel[i], w));
        if (i > 0) CHECK(w.t_ms - last == 50);
        last = w.t_ms;
    }
    // 0: none; 10 ms: a frame every tick.
    REQUIRE(is_ack(fresh.cmd(proto::LinkConfigWire{0, 0})));
    size_t from = fresh.frames.size();
    fresh.advance_ms(1000);
    CHECK(fresh.of_type(proto::kTelemetry, from).empty());
    REQUIRE(is_ack(fresh.cmd(proto::LinkConfigWire{0, 10})));
    from = fresh.frames.size();
    fresh.advance_ms(1000);
    CHECK(fresh.of_type(proto::kTelemetry, from).size() >= 99);
}

TEST_CASE("EVENT detail and value: the boot events, in order, with the load result and the I2C status") {
    emu::EmulatorOptions o;
    o.reset_cause = hal::ResetCause::watchdog;
    o.ina219_present = false;
    Board b(o);
    // HELLO, then watchdog_reset, storage_defaults (blank), sensor_missing (address NACK).
    REQUIRE(b.frames.size() >= 4);
    CHECK(b.frames[0].type == proto::kHello);
    const auto ev = events(b);
    REQUIRE(ev.size() == 3);
    CHECK(ev[0].code == u8(proto::EventCode::watchdog_reset));
    CHECK(ev[0].detail == 0);
    CHECK(ev[0].value == 0);
    CHECK(ev[1].code == u8(proto::EventCode::storage_defaults));
    CHECK(ev[1].detail == static_cast<uint8_t>(LoadResult::blank));
    CHECK(ev[1].detail == 1);
    CHECK(ev[1].value == 0);
    CHECK(ev[2].code == u8(proto::EventCode::sensor_missing));
    CHECK(ev[2].detail == 0);
    CHECK(ev[2].value == 1);  // address NACK: no sensor

    // A saved record, then damaged: corrupt (2) when a byte changes, invalid (3) when a value
    // fails its check under a CRC that matches.
    Board c;
    REQUIRE(is_ack(c.cmd_empty(proto::kSaveCalibration)));
    constexpr uint16_t kRecordLen = 4 + proto::kGeometryWireSize + 9 * proto::kServoCalWireSize;
    uint8_t rec[kRecordLen + 2];
    REQUIRE(c.board.storage().read(kCalibrationAddr, rec, sizeof rec));
    uint8_t damaged[sizeof rec];
    std::memcpy(damaged, rec, sizeof rec);
    damaged[10] ^= 0x01;
    REQUIRE(c.board.storage().write(kCalibrationAddr, damaged, sizeof damaged));
    c.board.reset(hal::ResetCause::external);
    c.frames.clear();
    c.advance_ms(10);
    std::optional<proto::EventWire> e = find_event(events(c), proto::EventCode::storage_defaults);
    REQUIRE(e.has_value());
    CHECK(e->detail == 2);
    // Servo 0's min_us (the record's bytes 4 + 20 + 8..9) at 100 us, the CRC made to match.
    std::memcpy(damaged, rec, sizeof rec);
    const size_t min_at = 4 + proto::kGeometryWireSize + 8;
    damaged[min_at] = 100;
    damaged[min_at + 1] = 0;
    const uint16_t crc = proto::crc16_ccitt(damaged, kRecordLen);
    damaged[kRecordLen] = static_cast<uint8_t>(crc);
    damaged[kRecordLen + 1] = static_cast<uint8_t>(crc >> 8);
    REQUIRE(c.board.storage().write(kCalibrationAddr, damaged, sizeof damaged));
    c.board.reset(hal::ResetCause::external);
    c.frames.clear();
    c.advance_ms(10);
    e = find_event(events(c), proto::EventCode::storage_defaults);
    REQUIRE(e.has_value());
    CHECK(e->detail == 3);
}

TEST_CASE("EVENT values: the failsafe's silence, the over-current in mA, the low battery in mV, the IK's reason") {
    {
        Board b;
        REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{300, 0})));
        REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
        const size_t from = b.frames.size();
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
        wait_trial_done(b, from);
        std::optional<proto::EventWire> e = find_event(events(b, from), proto::EventCode::failsafe);
        REQUIRE(e.has_value());
        CHECK(e->detail == 0);
        CHECK(uint16_t(e->value) > 300);
        CHECK(uint16_t(e->value) <= 300 + 10);
    }
    {
        Board b;
        REQUIRE(is_ack(b.cmd(standing_feet())));
        const size_t from = b.frames.size();
        b.board.ina219().set_current_source([](uint64_t) { return 3200.0f; });
        b.advance_ms(300);
        std::optional<proto::EventWire> e = find_event(events(b, from), proto::EventCode::over_current);
        REQUIRE(e.has_value());
        CHECK(e->detail == 0);
        CHECK(uint16_t(e->value) >= 3150);  // mA (the INA219 reads 3.2 A within its 0.1 mA LSB and noise)
        CHECK(uint16_t(e->value) <= 3250);
        CHECK(status(b).fault_event == u8(proto::EventCode::over_current));
    }
    {
        Board b;
        REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{50, 1})));
        const size_t from = b.frames.size();
        b.board.ina219().set_supply_v(4.0f);
        for (int i = 0; i < 40; ++i) {
            b.cmd(proto::PingWire{});
            b.advance_ms(10);
        }
        std::optional<proto::EventWire> e = find_event(events(b, from), proto::EventCode::low_battery);
        REQUIRE(e.has_value());
        CHECK(e->detail == 0);
        CHECK(uint16_t(e->value) < 4300);  // mV: 4.0 V less the sag of the current
        CHECK(uint16_t(e->value) > 3500);
    }
    {
        Board b;
        proto::GeometryWire geo{};
        REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetGeometry), geo));
        geo.stance_height_cmm = 10400;
        geo.swing_height_cmm = 500;
        REQUIRE(is_ack(b.cmd(geo)));
        proto::GaitWire g = gl::proto::paper_active_gait_wire();
        g.stride_cmm = 6000;
        const size_t from = b.frames.size();
        CHECK(nack_of(b.cmd(g)).code == u8(proto::NackCode::unreachable));
        std::optional<proto::EventWire> e = find_event(events(b, from), proto::EventCode::unreachable_target);
        REQUIRE(e.has_value());
        CHECK(e->detail == proto::kParamPath);
        CHECK(uint16_t(e->value) >= static_cast<uint16_t>(IkStatus::not_finite));
        CHECK(uint16_t(e->value) <= static_cast<uint16_t>(IkStatus::near_singularity));
        // bad_parameter: detail the gene, value 0.
        g = gl::proto::paper_active_gait_wire();
        g.duty[1] = 10001;
        const size_t from2 = b.frames.size();
        CHECK(nack_of(b.cmd(g)).param_index == 4);
        e = find_event(events(b, from2), proto::EventCode::bad_parameter);
        REQUIRE(e.has_value());
        CHECK(e->detail == 4);
        CHECK(uint16_t(e->value) == 0);
    }
}

TEST_CASE("GET_GAIT: no_result before any gait and after a SET_GEOMETRY that invalidates it") {
    Board b;
    CHECK(nack_of(b.cmd_empty(proto::kGetGait)).code == u8(proto::NackCode::no_result));
    proto::GaitWire g = gl::proto::paper_active_gait_wire();
    g.stride_cmm = 6000;  // reachable under the default geometry
    REQUIRE(is_ack(b.cmd(g)));
    proto::GaitWire got{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetGait), got));
    CHECK(uint16_t(got.stride_cmm) == 6000);
    proto::GeometryWire geo{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetGeometry), geo));
    geo.stance_height_cmm = 10400;  // the 60 mm stride no longer reachable 104 mm down
    geo.swing_height_cmm = 500;
    REQUIRE(is_ack(b.cmd(geo)));
    CHECK(nack_of(b.cmd_empty(proto::kGetGait)).code == u8(proto::NackCode::no_result));
    const proto::NackWire n = nack_of(b.cmd(proto::StartTrialWire{1, 1}));
    CHECK(n.code == u8(proto::NackCode::wrong_state));
    CHECK(n.param_index == proto::kParamNone);
}

TEST_CASE("a trial lasts cycles x T to the next tick, TRIAL_DONE and GET_TRIAL_RESULT hold the same record") {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
    CHECK(nack_of(b.cmd_empty(proto::kGetTrialResult)).code == u8(proto::NackCode::no_result));
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));  // T = 790 ms
    size_t from = b.frames.size();
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{2, 1})));
    wait_trial_done(b, from);
    const proto::Frame done = b.of_type(proto::kTrialDone, from)[0];
    proto::TrialDoneWire t{};
    REQUIRE(proto::decode(done, t));
    CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::completed));
    CHECK(uint32_t(t.duration_ms) >= 1580);
    CHECK(uint32_t(t.duration_ms) <= 1590);
    CHECK(uint16_t(t.cycles_done) == 2);
    CHECK(uint16_t(t.samples) >= 157);  // one per tick
    CHECK(uint16_t(t.samples) <= 159);
    const proto::Frame r = b.cmd_empty(proto::kGetTrialResult);
    REQUIRE(r.len == 1 + proto::kTrialDoneWireSize);
    CHECK(std::memcmp(r.payload + 1, done.payload, proto::kTrialDoneWireSize) == 0);

    // Stopped after 1000 ms: the measured time, one whole cycle. During the trial,
    // GET_TRIAL_RESULT is still the previous trial's.
    from = b.frames.size();
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{5, 1})));
    const uint64_t start = b.board.now_us();
    b.advance_ms(500);
    proto::TrialDoneWire prev{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetTrialResult), prev));
    CHECK(uint32_t(prev.duration_ms) == uint32_t(t.duration_ms));
    b.board.advance_us(start + 1000000 - b.board.now_us());
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    wait_trial_done(b, from);
    REQUIRE(proto::decode(b.of_type(proto::kTrialDone, from)[0], t));
    CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::stopped_by_host));
    CHECK(uint32_t(t.duration_ms) >= 1000);
    CHECK(uint32_t(t.duration_ms) <= 1002);
    CHECK(uint16_t(t.cycles_done) == 1);
}

TEST_CASE("CLEAR_FAULT: fault to idle with the servos off, a current still too high faults again") {
    Board b;
    REQUIRE(is_ack(b.cmd_empty(proto::kClearFault)));  // idle: nothing
    CHECK(status(b).state == u8(State::idle));
    REQUIRE(is_ack(b.cmd(standing_feet())));
    b.board.ina219().set_current_source([](uint64_t) { return 3200.0f; });
    b.advance_ms(300);
    REQUIRE(status(b).state == u8(State::fault));
    REQUIRE(is_ack(b.cmd_empty(proto::kClearFault)));
    proto::StatusWire s = status(b);
    CHECK(s.state == u8(State::idle));
    CHECK(s.fault_event == 0);
    CHECK(b.board.servos().commanded_us(0) == 0);
    b.advance_ms(300);  // still 3.2 A
    CHECK(status(b).state == u8(State::fault));
}
