// The command handler: replies, parameter validation naming the parameter, retransmissions not
// re-executed, state rules, calibration persistence.
#include <doctest/doctest.h>

#include "board_fixture.h"
#include "protocol/version.h"

using namespace gl;
using namespace gl::test;

TEST_CASE("boot sends HELLO with version, reset cause, boot counter and the defaults flag") {
    emu::EmulatorOptions o;
    o.reset_cause = hal::ResetCause::brown_out;
    Board b(o);
    auto hellos = b.of_type(proto::kHello);
    REQUIRE(hellos.size() == 1);
    proto::HelloBody h{};
    REQUIRE(proto::decode(hellos[0], h));
    CHECK(h.proto_major == proto::kProtocolMajor);
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::brown_out));
    CHECK(uint16_t(h.boot_counter) == 1);
    CHECK((h.flags & proto::kHelloFlagCalibrationDefaults) != 0);  // blank EEPROM
    CHECK((h.flags & proto::kHelloFlagCurrentSensorOk) != 0);
    CHECK((h.capabilities & proto::kCapEmulator) != 0);
    auto events = b.of_type(proto::kEvent);
    REQUIRE(!events.empty());
    proto::EventWire e{};
    REQUIRE(proto::decode(events[0], e));
    CHECK(e.code == static_cast<uint8_t>(proto::EventCode::storage_defaults));

    proto::Frame r = b.cmd_empty(proto::kHelloRequest);
    proto::HelloBody h2{};
    REQUIRE(proto::decode_ack(r, h2));
    CHECK(uint16_t(h2.boot_counter) == uint16_t(h.boot_counter));
}

TEST_CASE("SET_GAIT names the offending gene in the NACK and in an EVENT") {
    Board b;
    CHECK(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));

    struct Case {
        const char* what;
        void (*mutate)(proto::GaitWire&);
        uint8_t param;
        proto::NackCode code;
    };
    const Case cases[] = {
        {"T too short", [](proto::GaitWire& g) { g.period_ms = 99; }, 0, proto::NackCode::bad_parameter},
        {"T too long", [](proto::GaitWire& g) { g.period_ms = 5001; }, 0, proto::NackCode::bad_parameter},
        {"phi1 = 1", [](proto::GaitWire& g) { g.phase[0] = 10000; }, 1, proto::NackCode::bad_parameter},
        {"psi2 > 1", [](proto::GaitWire& g) { g.duty[1] = 10001; }, 4, proto::NackCode::bad_parameter},
        {"phib = 1", [](proto::GaitWire& g) { g.phase[4] = 10000; }, 9, proto::NackCode::bad_parameter},
        {"psib > 1", [](proto::GaitWire& g) { g.duty[4] = 20000; }, 10, proto::NackCode::bad_parameter},
        {"L > 60", [](proto::GaitWire& g) { g.stride_cmm = 6001; }, 11, proto::NackCode::bad_parameter},
    };
    for (const Case& c : cases) {
        CAPTURE(c.what);
        proto::GaitWire g = gl::proto::paper_active_gait_wire();
        c.mutate(g);
        size_t before = b.frames.size();
        proto::Frame r = b.cmd(g);
        REQUIRE(r.type == proto::kNack);
        proto::NackWire n = nack_of(r);
        CHECK(n.code == static_cast<uint8_t>(c.code));
        CHECK(n.param_index == c.param);
        auto ev = b.of_type(proto::kEvent, before);
        REQUIRE(ev.size() == 1);
        proto::EventWire e{};
        REQUIRE(proto::decode(ev[0], e));
        CHECK(e.code == static_cast<uint8_t>(proto::EventCode::bad_parameter));
        CHECK(e.detail == c.param);
    }
    // The last good gait is still the one in force.
    proto::GaitWire got{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetGait), got));
    CHECK(uint16_t(got.period_ms) == 790);
    CHECK(uint16_t(got.duty[1]) == 3000);
}

TEST_CASE("a gait whose foot path leaves the workspace is refused as unreachable (path)") {
    Board b;
    // A stance line 104 mm below the axes: the standing pose is reachable, a 60 mm stride is not.
    proto::Frame r = b.cmd_empty(proto::kGetGeometry);
    proto::GeometryWire geo{};
    REQUIRE(proto::decode_ack(r, geo));
    geo.stance_height_cmm = 10400;
    geo.swing_height_cmm = 500;
    REQUIRE(is_ack(b.cmd(geo)));
    proto::GaitWire g = gl::proto::paper_active_gait_wire();
    g.stride_cmm = 6000;
    proto::NackWire n = nack_of(b.cmd(g));
    CHECK(n.code == static_cast<uint8_t>(proto::NackCode::unreachable));
    CHECK(n.param_index == proto::kParamPath);
}

TEST_CASE("a retransmitted command (the identical frame) is answered again but not executed twice") {
    Board b;
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    proto::Frame start;
    REQUIRE(proto::encode(proto::StartTrialWire{20, 1}, start, 0));
    proto::Frame first = b.request(start, uint8_t{77});
    REQUIRE(is_ack(first));
    b.advance_ms(200);
    // A second START_TRIAL with a *new* seq is refused: a trial is running...
    proto::Frame other = b.request(start, uint8_t{78});
    CHECK(nack_of(other).code == static_cast<uint8_t>(proto::NackCode::wrong_state));
    // A retransmission of seq 78 gets the very same reply.
    proto::Frame again = b.request(start, uint8_t{78});
    CHECK(again.type == other.type);
    CHECK(again.len == other.len);
    CHECK(memcmp(again.payload, other.payload, other.len) == 0);

    // STOP then STOP again with the same seq: the trial ends once (one TRIAL_DONE).
    size_t before = b.frames.size();
    proto::Frame stop;
    REQUIRE(proto::encode_empty(proto::kStop, stop, 0));
    REQUIRE(is_ack(b.request(stop, uint8_t{90})));
    REQUIRE(is_ack(b.request(stop, uint8_t{90})));
    b.advance_ms(50);
    CHECK(b.of_type(proto::kTrialDone, before).size() == 1);

    // And START_TRIAL retransmitted with its seq right after it was executed starts only once:
    REQUIRE(is_ack(b.request(start, uint8_t{91})));
    b.advance_ms(100);
    CHECK(is_ack(b.request(start, uint8_t{91})));  // not NACK wrong_state: not re-executed
}

TEST_CASE("a repeated SET_SERVO_CAL gets its ACK again, a repeated read-only command is answered afresh") {
    Board b;
    proto::ServoCalWire cal{};
    cal.index = 2;
    cal.centre_us = 1550;
    cal.direction = -1;
    cal.scale_dus_per_rad = 6366;
    cal.zero_cdeg = 1000;
    cal.min_us = 700;
    cal.max_us = 2300;
    proto::Frame set;
    REQUIRE(proto::encode(cal, set, 0));
    const proto::Frame first = b.request(set, uint8_t{40});
    REQUIRE(is_ack(first));
    REQUIRE(first.len == 1);  // the acked type, no body (docs/protocol.md)
    const proto::Frame again = b.request(set, uint8_t{40});
    CHECK(again.type == first.type);
    CHECK(again.seq == 40);
    CHECK(again.len == first.len);
    CHECK(memcmp(again.payload, first.payload, first.len) == 0);
    // A NACK, the longest reply that is kept (3 bytes), comes back whole, not truncated to the
    // cache.
    cal.min_us = 2400;  // above max_us
    REQUIRE(proto::encode(cal, set, 0));
    const proto::Frame refused = b.request(set, uint8_t{43});
    REQUIRE(refused.type == proto::kNack);
    REQUIRE(refused.len == proto::kNackWireSize);
    const proto::Frame refused_again = b.request(set, uint8_t{43});
    CHECK(refused_again.type == proto::kNack);
    CHECK(refused_again.len == refused.len);
    CHECK(memcmp(refused_again.payload, refused.payload, refused.len) == 0);

    // GET_STATUS carries the uptime: a retransmission is run again, so it reports a later one.
    proto::Frame status;
    REQUIRE(proto::encode_empty(proto::kGetStatus, status, 0));
    const proto::Frame s1 = b.request(status, uint8_t{41});
    b.advance_ms(300);
    const proto::Frame s2 = b.request(status, uint8_t{41});
    REQUIRE(is_ack(s1));
    REQUIRE(is_ack(s2));
    CHECK(s2.seq == 41);
    proto::StatusWire w1{}, w2{};
    proto::Reader r1(s1.payload + 1, uint8_t(s1.len - 1)), r2(s2.payload + 1, uint8_t(s2.len - 1));
    REQUIRE(proto::read(r1, w1));
    REQUIRE(proto::read(r2, w2));
    CHECK(uint32_t(w2.uptime_ms) >= w1.uptime_ms + 300);
    // GET_GEOMETRY (21 bytes, longer than what is kept) answered twice, identically.
    proto::Frame geo;
    REQUIRE(proto::encode_empty(proto::kGetGeometry, geo, 0));
    const proto::Frame g1 = b.request(geo, uint8_t{42});
    const proto::Frame g2 = b.request(geo, uint8_t{42});
    REQUIRE(g1.len == 1 + proto::kGeometryWireSize);
    CHECK(g2.len == g1.len);
    CHECK(memcmp(g1.payload, g2.payload, g1.len) == 0);
}

TEST_CASE("START_TRIAL needs a gait and valid arguments, HOLD_POSE names the unreachable leg's x field") {
    Board b;
    CHECK(nack_of(b.cmd(proto::StartTrialWire{7, 1})).code == static_cast<uint8_t>(proto::NackCode::wrong_state));
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    auto n0 = nack_of(b.cmd(proto::StartTrialWire{0, 1}));
    CHECK(n0.param_index == 0);
    auto n1 = nack_of(b.cmd(proto::StartTrialWire{7, 2}));
    CHECK(n1.param_index == 1);

    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (int leg = 0; leg < 4; ++leg) {
        p.value[2 * leg] = 0;
        p.value[2 * leg + 1] = -8000;
    }
    CHECK(is_ack(b.cmd(p)));
    p.value[2 * 2 + 1] = -20000;  // leg 2 (RH) 200 mm down: out of reach
    auto n = nack_of(b.cmd(p));
    CHECK(n.code == static_cast<uint8_t>(proto::NackCode::unreachable));
    CHECK(n.param_index == 1 + 2 * 2);  // HoldPoseWire field value[4], leg 2's x
}

TEST_CASE("bad lengths and unknown types are NACKed, garbage is survived") {
    Board b;
    proto::Frame f{};
    f.type = proto::kSetGait;
    f.len = 5;
    CHECK(nack_of(b.request(f)).code == static_cast<uint8_t>(proto::NackCode::bad_length));
    f.type = 0x3F;
    f.len = 0;
    CHECK(nack_of(b.request(f)).code == static_cast<uint8_t>(proto::NackCode::unknown_type));
    std::vector<uint8_t> junk = {0x12, 0x00, 0xFF, 0x34, 0x56, 0x00, 0x01, 0x02, 0x03};
    b.board.host_link()->host_write(junk);
    CHECK(is_ack(b.cmd_empty(proto::kHelloRequest)));
}

TEST_CASE("servo calibration is validated field by field and survives a reset once saved") {
    emu::EmulatorOptions o;  // in-memory EEPROM survives board.reset()
    Board b(o);
    proto::ServoCalWire c{3, 1400, -1, 6366, 1234, 900, 2100};
    REQUIRE(is_ack(b.cmd(c)));
    proto::ServoCalWire bad = c;
    bad.min_us = 400;
    CHECK(nack_of(b.cmd(bad)).param_index == 5);
    bad = c;
    bad.max_us = 2600;
    CHECK(nack_of(b.cmd(bad)).param_index == 6);
    bad = c;
    bad.centre_us = 2200;
    CHECK(nack_of(b.cmd(bad)).param_index == 1);
    bad = c;
    bad.direction = 0;
    CHECK(nack_of(b.cmd(bad)).param_index == 2);
    bad = c;
    bad.index = 9;
    CHECK(nack_of(b.cmd(bad)).param_index == 0);

    REQUIRE(is_ack(b.cmd_empty(proto::kSaveCalibration)));
    b.board.reset(hal::ResetCause::external);
    b.frames.clear();
    b.advance_ms(5);
    auto hellos = b.of_type(proto::kHello);
    REQUIRE(hellos.size() == 1);
    proto::HelloBody h{};
    REQUIRE(proto::decode(hellos[0], h));
    CHECK(uint16_t(h.boot_counter) == 2);
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::external));
    CHECK((h.flags & proto::kHelloFlagCalibrationDefaults) == 0);
    proto::ServoCalWire got{};
    REQUIRE(proto::decode_ack(b.cmd(proto::ServoIndexWire{3}), got));
    CHECK(uint16_t(got.centre_us) == 1400);
    CHECK(got.direction == -1);
    CHECK(uint16_t(got.scale_dus_per_rad) == 6366);
    CHECK(int16_t(got.zero_cdeg) == 1234);
    CHECK(uint16_t(got.min_us) == 900);
    CHECK(uint16_t(got.max_us) == 2100);
}
