#include <doctest/doctest.h>

#include <string>

#include "frame_helpers.h"
#include "protocol/version.h"
#include "sample_messages.h"

using namespace gl::proto;
using namespace gl::proto::testing;

namespace {

void le16(Bytes& b, unsigned v) {
    b.push_back(static_cast<uint8_t>(v & 0xFF));
    b.push_back(static_cast<uint8_t>((v >> 8) & 0xFF));
}
void le32(Bytes& b, uint32_t v) {
    for (int k = 0; k < 4; ++k) b.push_back(static_cast<uint8_t>(v >> (8 * k)));
}
Bytes payload_of(const Frame& f) { return Bytes(f.payload, f.payload + f.len); }

// Encodes x, checks the payload against the layout written from the protocol table, sends the
// frame through the real codec and decodes it back; returns the decoded value.
template <class T>
T round_trip(const T& x, uint8_t type, const Bytes& expect_payload) {
    Frame f{};
    REQUIRE(encode(x, f, 0x5C));
    CHECK(f.type == type);
    CHECK(f.seq == 0x5C);
    CHECK(payload_of(f) == expect_payload);
    FrameDecoder d;
    const auto got = feed(d, wire(f));
    REQUIRE(got.size() == 1);
    T y{};
    REQUIRE(decode(got[0], y));
    return y;
}

// Same length, other type; and length +-1: decode must refuse.
template <class T>
void check_strict(const T& x) {
    Frame f{};
    REQUIRE(encode(x, f, 1));
    T y{};
    Frame g = f;
    g.type = static_cast<uint8_t>(f.type ^ 0x01);
    CHECK_FALSE(decode(g, y));
    if (f.len < kMaxPayload) {
        g = f;
        g.payload[g.len++] = 0;
        CHECK_FALSE(decode(g, y));
    }
    if (f.len > 0) {
        g = f;
        --g.len;
        CHECK_FALSE(decode(g, y));
    }
}

}  // namespace

TEST_CASE("version 1.2, only the same major is compatible") {
    CHECK(kProtocolMajor == 1);
    CHECK(kProtocolMinor == 2);
    CHECK(version_compatible(1));
    CHECK_FALSE(version_compatible(0));
    CHECK_FALSE(version_compatible(2));
}

TEST_CASE("payload sizes are the ones of the protocol table") {
    Frame f{};
    encode(gl::proto::paper_active_gait_wire(), f, 0);
    CHECK(f.len == 24);
    encode(samples::servo_cal(), f, 0);
    CHECK(f.len == 12);
    encode(samples::geometry(), f, 0);
    CHECK(f.len == 20);
    encode(samples::link_config(), f, 0);
    CHECK(f.len == 4);
    encode(samples::hold_pose(), f, 0);
    CHECK(f.len == 19);
    encode(samples::start_trial(), f, 0);
    CHECK(f.len == 3);
    encode(samples::hello(), f, 0);
    CHECK(f.len == 13);
    encode(samples::telemetry(), f, 0);
    CHECK(f.len == 37);
    encode(samples::trial_done(), f, 0);
    CHECK(f.len == 17);
    encode(samples::event(), f, 0);
    CHECK(f.len == 4);
    encode(samples::nack(), f, 0);
    CHECK(f.len == 3);
    encode_ack(samples::status(), f, 0);
    CHECK(f.len == 1 + 10);
}

TEST_CASE("SET_GAIT round trip and layout") {
    const GaitWire g = gl::proto::paper_active_gait_wire();
    Bytes p;
    le16(p, 790);
    for (unsigned v : {5800, 1300, 1300, 2000, 800}) le16(p, v);
    for (unsigned v : {5600, 3000, 4300, 5200, 5000}) le16(p, v);
    le16(p, 3500);
    const GaitWire y = round_trip(g, kSetGait, p);
    CHECK(y.period_ms == 790);
    for (int i = 0; i < 5; ++i) {
        CHECK(y.phase[i] == g.phase[i]);
        CHECK(y.duty[i] == g.duty[i]);
    }
    CHECK(y.stride_cmm == 3500);
    check_strict(g);
}

TEST_CASE("SET_SERVO_CAL / GET_SERVO_CAL round trip and layout") {
    Bytes p = {5};
    le16(p, 1500);
    p.push_back(0xFF);  // direction -1
    le16(p, 6366);
    le16(p, static_cast<uint16_t>(-4500));
    le16(p, 600);
    le16(p, 2400);
    const ServoCalWire y = round_trip(samples::servo_cal(), kSetServoCal, p);
    CHECK(y.index == 5);
    CHECK(y.centre_us == 1500);
    CHECK(y.direction == -1);
    CHECK(y.scale_dus_per_rad == 6366);
    CHECK(y.zero_cdeg == -4500);
    CHECK(y.min_us == 600);
    CHECK(y.max_us == 2400);
    check_strict(samples::servo_cal());

    const ServoIndexWire q = round_trip(ServoIndexWire{8}, kGetServoCal, Bytes{8});
    CHECK(q.index == 8);
    check_strict(ServoIndexWire{8});
}

TEST_CASE("SET_GEOMETRY round trip and layout") {
    Bytes p;
    for (unsigned v : {7, 3500, 4200, 6800, 500, 8000, 1500}) le16(p, v);
    le16(p, static_cast<uint16_t>(-250));
    le16(p, 1500);
    le16(p, 600);
    const GeometryWire y = round_trip(samples::geometry(), kSetGeometry, p);
    CHECK(y.robot_id == 7);
    CHECK(y.axis_separation_cmm == 3500);
    CHECK(y.crank_cmm == 4200);
    CHECK(y.distal_cmm == 6800);
    CHECK(y.singularity_margin_cdeg == 500);
    CHECK(y.stance_height_cmm == 8000);
    CHECK(y.swing_height_cmm == 1500);
    CHECK(y.x_offset_cmm == -250);
    CHECK(y.back_amplitude_cdeg == 1500);
    CHECK(y.max_slew_deg_s == 600);
    check_strict(samples::geometry());
}

TEST_CASE("SET_LINK_CONFIG, START_TRIAL round trips and layouts") {
    Bytes p;
    le16(p, 500);
    le16(p, 20);
    const LinkConfigWire l = round_trip(samples::link_config(), kSetLinkConfig, p);
    CHECK(l.failsafe_timeout_ms == 500);
    CHECK(l.telemetry_period_ms == 20);
    check_strict(samples::link_config());

    const StartTrialWire s = round_trip(samples::start_trial(), kStartTrial, Bytes{7, 0, 0xFF});
    CHECK(s.cycles == 7);
    CHECK(s.direction == -1);
    check_strict(samples::start_trial());

    const SteeringWire st = round_trip(samples::steering(), kSetSteering, Bytes{100, 0xD8});
    CHECK(st.left_pct == 100);
    CHECK(st.right_pct == -40);
    check_strict(samples::steering());
}

TEST_CASE("HOLD_POSE round trip in both modes") {
    HoldPoseWire h = samples::hold_pose();
    Bytes p = {0};
    for (int leg = 0; leg < 4; ++leg) {
        le16(p, static_cast<uint16_t>(-1750 + 1000 * leg));
        le16(p, static_cast<uint16_t>(-8000));
    }
    le16(p, static_cast<uint16_t>(-1234));
    HoldPoseWire y = round_trip(h, kHoldPose, p);
    CHECK(y.mode == kHoldFootTargets);
    CHECK(hold_foot_x(y, 3) == 1250);
    CHECK(hold_foot_y(y, 2) == -8000);
    CHECK(hold_back(y) == -1234);

    h.mode = kHoldServoAngles;
    Bytes q = {1};
    for (int c = 0; c < 9; ++c) {
        h.value[c] = static_cast<int16_t>(-9000 + 2000 * c);
        le16(q, static_cast<uint16_t>(h.value[c]));
    }
    y = round_trip(h, kHoldPose, q);
    CHECK(y.mode == kHoldServoAngles);
    for (int c = 0; c < 9; ++c) CHECK(int16_t(y.value[c]) == -9000 + 2000 * c);
    check_strict(h);
}

TEST_CASE("PING round trip with 0..16 echo bytes, 17 refused") {
    for (uint8_t n = 0; n <= kPingMaxEcho; ++n) {
        PingWire p{};
        p.len = n;
        Bytes expect;
        for (uint8_t i = 0; i < n; ++i) {
            p.echo[i] = static_cast<uint8_t>(i * 17);
            expect.push_back(p.echo[i]);
        }
        const PingWire y = round_trip(p, kPing, expect);
        CHECK(y.len == n);
        CHECK(Bytes(y.echo, y.echo + y.len) == expect);
    }
    PingWire too_long{};
    too_long.len = kPingMaxEcho + 1;
    Frame f{};
    CHECK_FALSE(encode(too_long, f, 1));
    f = make_frame(kPing, 1, Bytes(kPingMaxEcho + 1, 0x55));
    PingWire y{};
    CHECK_FALSE(decode(f, y));
}

TEST_CASE("HELLO, TELEMETRY, TRIAL_DONE, EVENT, NACK round trips and layouts") {
    Bytes hp = {1, 0};
    le16(hp, 0x0102);
    le16(hp, 7);
    le16(hp, 42);
    hp.push_back(4);
    hp.push_back(kHelloFlagCurrentSensorOk);
    le16(hp, kCapTelemetry | kCapCurrentSensor | kCapStorage);
    hp.push_back(48);
    const HelloBody h = round_trip(samples::hello(), kHello, hp);
    CHECK(h.proto_major == 1);
    CHECK(h.fw_version == 0x0102);
    CHECK(h.boot_counter == 42);
    CHECK(h.reset_cause == 4);
    CHECK(h.capabilities == 7);
    CHECK(h.max_payload == 48);
    check_strict(samples::hello());

    Bytes tp;
    le32(tp, 3600000u);
    tp.push_back(2);
    le16(tp, static_cast<uint16_t>(-12345));
    le16(tp, 5021);
    le32(tp, static_cast<uint32_t>(-2000000000));
    le32(tp, 2000000000u);
    le16(tp, 6);
    for (int i = 0; i < 9; ++i) le16(tp, static_cast<unsigned>(1000 + 111 * i));
    const TelemetryWire t = round_trip(samples::telemetry(), kTelemetry, tp);
    CHECK(t.t_ms == 3600000u);
    CHECK(t.current_dma == -12345);
    CHECK(t.charge_uas == -2000000000);
    CHECK(t.energy_uj == 2000000000);
    CHECK(t.servo_us[8] == 1888);
    check_strict(samples::telemetry());

    Bytes dp;
    le32(dp, 5530);
    le32(dp, 1800000);
    le32(dp, 9000000);
    le16(dp, 7);
    dp.push_back(1);
    le16(dp, 553);
    const TrialDoneWire d = round_trip(samples::trial_done(), kTrialDone, dp);
    CHECK(d.duration_ms == 5530);
    CHECK(d.energy_uj == 9000000);
    CHECK(d.end_reason == static_cast<uint8_t>(EndReason::stopped_by_host));
    CHECK(d.samples == 553);
    check_strict(samples::trial_done());

    Bytes ep = {4, 11};
    le16(ep, 6001);
    const EventWire e = round_trip(samples::event(), kEvent, ep);
    CHECK(e.code == 4);
    CHECK(e.detail == kParamStride);
    CHECK(e.value == 6001);
    check_strict(samples::event());

    const NackWire n = round_trip(samples::nack(), kNack, Bytes{kSetGait, 3, 4});
    CHECK(n.acked_type == kSetGait);
    CHECK(n.code == static_cast<uint8_t>(NackCode::bad_parameter));
    CHECK(n.param_index == param_duty(1));
    check_strict(samples::nack());
}

TEST_CASE("payload-less commands encode empty and refuse any payload") {
    const uint8_t types[] = {kHelloRequest,   kGetGait,    kGetGeometry, kSaveCalibration, kStop, kGetStatus,
                             kGetTrialResult, kClearFault, kLimp};
    Frame f{};
    encode(HelloRequest{}, f, 1);
    CHECK(f.type == kHelloRequest);
    encode(GetGait{}, f, 1);
    CHECK(f.type == kGetGait);
    encode(GetGeometry{}, f, 1);
    CHECK(f.type == kGetGeometry);
    encode(SaveCalibration{}, f, 1);
    CHECK(f.type == kSaveCalibration);
    encode(Stop{}, f, 1);
    CHECK(f.type == kStop);
    encode(GetStatus{}, f, 1);
    CHECK(f.type == kGetStatus);
    encode(GetTrialResult{}, f, 1);
    CHECK(f.type == kGetTrialResult);
    encode(ClearFault{}, f, 1);
    CHECK(f.type == kClearFault);
    CHECK(f.len == 0);
    for (uint8_t t : types) {
        CAPTURE(t);
        Frame e{};
        REQUIRE(encode_empty(t, e, 9));
        CHECK(decode_empty(e, t));
        CHECK(is_command(t));
        Frame g = make_frame(t, 9, {0});
        CHECK_FALSE(decode_empty(g, t));
    }
    Stop s;
    CHECK(decode(make_frame(kStop, 1, {}), s));
    CHECK_FALSE(decode(make_frame(kStop, 1, {0x00}), s));
    CHECK_FALSE(decode(make_frame(kClearFault, 1, {}), s));
    ClearFault c;
    CHECK(decode(make_frame(kClearFault, 1, {}), c));
    Limp l;
    encode(Limp{}, f, 1);
    CHECK(f.type == kLimp);
    CHECK(f.len == 0);
    CHECK(decode(make_frame(kLimp, 1, {}), l));
    CHECK_FALSE(decode(make_frame(kLimp, 1, {0x00}), l));
}

TEST_CASE("typed ACKs carry the acked command type and exactly the body") {
    Frame f{};
    REQUIRE(encode_ack(samples::status(), f, 0x33));
    CHECK(f.type == kAck);
    CHECK(f.seq == 0x33);
    Bytes p = {kGetStatus, 2, 0};
    le32(p, 123456789u);
    le16(p, 65535);
    le16(p, 3);
    CHECK(payload_of(f) == p);
    StatusWire s{};
    REQUIRE(decode_ack(f, s));
    CHECK(s.state == 2);
    CHECK(uint32_t(s.uptime_ms) == 123456789u);
    CHECK(uint16_t(s.rx_frames_ok) == 65535);
    CHECK(uint16_t(s.rx_frames_bad) == 3);

    // An ACK of another command with a body of the same size is not a status reply.
    Frame other = f;
    other.payload[0] = kGetGait;
    CHECK_FALSE(decode_ack(other, s));
    // Wrong body length.
    Frame shorter = f;
    --shorter.len;
    CHECK_FALSE(decode_ack(shorter, s));

    GaitWire g{};
    REQUIRE(encode_ack(gl::proto::paper_active_gait_wire(), f, 2));
    CHECK(f.payload[0] == kGetGait);
    REQUIRE(decode_ack(f, g));
    CHECK(uint16_t(g.period_ms) == 790);
    GaitWire set_gait{};
    CHECK_FALSE(decode(f, set_gait));  // an ACK is not a SET_GAIT

    HelloBody h{};
    REQUIRE(encode_ack(samples::hello(), f, 3));
    CHECK(f.payload[0] == kHelloRequest);
    REQUIRE(decode_ack(f, h));
    CHECK(uint16_t(h.boot_counter) == 42);

    PingAckWire pa{};
    REQUIRE(encode_ack(samples::ping_ack(), f, 4));
    CHECK(f.len == 1 + 4 + 3);
    REQUIRE(decode_ack(f, pa));
    CHECK(uint32_t(pa.uptime_ms) == 0xDEADBEEFu);
    CHECK(pa.len == 3);
    CHECK(pa.echo[2] == 2);

    ServoCalWire sc{};
    REQUIRE(encode_ack(samples::servo_cal(), f, 5));
    CHECK(f.payload[0] == kGetServoCal);
    REQUIRE(decode_ack(f, sc));
    CHECK(int16_t(sc.zero_cdeg) == -4500);

    GeometryWire ge{};
    REQUIRE(encode_ack(samples::geometry(), f, 6));
    CHECK(f.payload[0] == kGetGeometry);
    REQUIRE(decode_ack(f, ge));
    CHECK(int16_t(ge.x_offset_cmm) == -250);

    TrialDoneWire td{};
    REQUIRE(encode_ack(samples::trial_done(), f, 7));
    CHECK(f.payload[0] == kGetTrialResult);
    REQUIRE(decode_ack(f, td));
    CHECK(uint16_t(td.samples) == 553);
}

TEST_CASE("raw ACK: empty body, longest body, too long, malformed") {
    Frame f{};
    REQUIRE(encode_ack(kSetGait, nullptr, 0, f, 8));
    uint8_t t = 0;
    const uint8_t* body = nullptr;
    uint8_t n = 0xFF;
    REQUIRE(decode_ack(f, t, body, n));
    CHECK(t == kSetGait);
    CHECK(n == 0);

    uint8_t big[kMaxPayload] = {};
    for (int i = 0; i < kMaxPayload; ++i) big[i] = static_cast<uint8_t>(i);
    REQUIRE(encode_ack(kPing, big, kMaxAckBody, f, 9));
    CHECK(f.len == kMaxPayload);
    REQUIRE(decode_ack(f, t, body, n));
    CHECK(n == kMaxAckBody);
    CHECK(body[kMaxAckBody - 1] == kMaxAckBody - 1);
    CHECK_FALSE(encode_ack(kPing, big, kMaxAckBody + 1, f, 9));
    CHECK_FALSE(encode_ack(kPing, nullptr, 3, f, 9));

    CHECK_FALSE(decode_ack(make_frame(kAck, 1, {}), t, body, n));       // no acked type
    CHECK_FALSE(decode_ack(make_frame(kNack, 1, {0x10}), t, body, n));  // not an ACK
}

TEST_CASE("a failed decode leaves the target untouched") {
    GaitWire g = gl::proto::paper_active_gait_wire();
    Frame f = make_frame(kSetGait, 1, Bytes(23, 0x00));
    CHECK_FALSE(decode(f, g));
    CHECK(uint16_t(g.period_ms) == 790);
    CHECK(uint16_t(g.stride_cmm) == 3500);
}

TEST_CASE("names for logs") {
    CHECK(std::string(type_name(kSetGait)) == "SET_GAIT");
    CHECK(std::string(type_name(kGetTrialResult)) == "GET_TRIAL_RESULT");
    CHECK(std::string(type_name(kNack)) == "NACK");
    CHECK(std::string(type_name(0x99)) == "?");
    CHECK(std::string(nack_name(3)) == "bad_parameter");
    CHECK(std::string(nack_name(8)) == "fault_active");
    CHECK(std::string(nack_name(0)) == "?");
    CHECK(std::string(event_name(10)) == "boot");
    CHECK(std::string(event_name(1)) == "watchdog_reset");
    CHECK(std::string(event_name(11)) == "rx_overrun");
    CHECK(std::string(event_name(12)) == "?");
    CHECK(std::string(end_reason_name(0)) == "completed");
    CHECK(std::string(end_reason_name(7)) == "fault");
    CHECK(std::string(end_reason_name(8)) == "released");
    CHECK(std::string(end_reason_name(9)) == "?");
    CHECK(std::string(type_name(kSetSteering)) == "SET_STEERING");
    CHECK(std::string(type_name(kLimp)) == "LIMP");
    CHECK(std::string(state_name(2)) == "running_trial");
    CHECK(std::string(state_name(4)) == "?");
    CHECK(std::string(reset_cause_name(3)) == "brown_out");
    CHECK(std::string(param_name(0)) == "T");
    CHECK(std::string(param_name(param_duty(1))) == "psi2");
    CHECK(std::string(param_name(param_phase(4))) == "phib");
    CHECK(std::string(param_name(kParamStride)) == "L");
    CHECK(std::string(param_name(kParamPath)) == "path");
    CHECK(std::string(param_name(kParamNone)) == "none");
    CHECK(std::string(param_name(13)) == "?");
}

TEST_CASE("is_command separates host commands from device messages") {
    for (int t = 0; t < 256; ++t) {
        const bool known_device =
            t == kHello || t == kTelemetry || t == kTrialDone || t == kEvent || t == kAck || t == kNack;
        if (known_device) CHECK_FALSE(is_command(static_cast<uint8_t>(t)));
        if (is_command(static_cast<uint8_t>(t))) CHECK(std::string(type_name(static_cast<uint8_t>(t))) != "?");
    }
    CHECK(is_command(kSetGait));
    CHECK(is_command(kClearFault));
    CHECK(is_command(kSetSteering));
    CHECK(is_command(kLimp));
    CHECK_FALSE(is_command(0x03));
    CHECK_FALSE(is_command(0x28));
}
