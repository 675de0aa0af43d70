// The retransmission rule (docs/protocol.md section 3.2): a frame identical to the last executed
// command (type, seq, payload length and CRC) is not executed again; a state-changing command's
// reply comes back byte for byte, a read-only one is answered from the current state. Any other
// frame is a new command, whatever its seq.
#include <doctest/doctest.h>

#include <cstring>
#include <optional>

#include "board_fixture.h"
#include "frame_helpers.h"
#include "core/firmware.h"
#include "protocol/crc16.h"

using namespace gl;
using namespace gl::test;
using gl::proto::testing::same_frame;

namespace {

proto::Frame frame_of(uint8_t type, std::initializer_list<uint8_t> payload) {
    proto::Frame f{};
    f.type = type;
    f.len = static_cast<uint8_t>(payload.size());
    std::copy(payload.begin(), payload.end(), f.payload);
    return f;
}

uint16_t crc_of(const proto::Frame& f) {
    uint8_t raw[2 + proto::kMaxPayload];
    raw[0] = f.type;
    raw[1] = f.seq;
    std::memcpy(raw + 2, f.payload, f.len);
    return proto::crc16_ccitt(raw, 2u + f.len);
}

// f with its last two payload bytes chosen so that its CRC is target (CRC-16 is linear: one of
// the 65536 choices does it).
std::optional<proto::Frame> with_crc(proto::Frame f, uint16_t target) {
    for (uint32_t v = 0; v < 0x10000; ++v) {
        f.payload[f.len - 2] = static_cast<uint8_t>(v);
        f.payload[f.len - 1] = static_cast<uint8_t>(v >> 8);
        if (crc_of(f) == target) return f;
    }
    return std::nullopt;
}

proto::StatusWire status(Board& b) {
    proto::StatusWire s{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
    return s;
}

uint8_t state(Board& b) { return status(b).state; }
constexpr uint8_t kIdle = static_cast<uint8_t>(proto::DeviceState::idle);
constexpr uint8_t kHolding = static_cast<uint8_t>(proto::DeviceState::holding_pose);
constexpr uint8_t kRunning = static_cast<uint8_t>(proto::DeviceState::running_trial);

proto::Frame standing_pose(int16_t dx_cmm = 0) {
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        proto::hold_foot_x(p, leg) = dx_cmm;
        proto::hold_foot_y(p, leg) = -8000;  // the default stance height
    }
    proto::Frame f;
    REQUIRE(proto::encode(p, f, 0));
    return f;
}

}  // namespace

TEST_CASE("a fresh board remembers no command: an all-zero record matches no frame") {
    // The firmware keeps the last command's seq, type, length and CRC, all zero at boot: the one
    // frame with type, seq and length 0 has the CRC 0x1D0F, so no frame can match.
    const uint8_t zero[2] = {0, 0};
    CHECK(proto::crc16_ccitt(zero, 2) == 0x1D0F);
    Board b;
    proto::Frame f{};  // type 0: not a command
    const proto::Frame r = b.request(f, uint8_t{0});
    CHECK(nack_of(r).code == static_cast<uint8_t>(proto::NackCode::unknown_type));
}

TEST_CASE("a retransmitted STOP is answered byte for byte and not executed: the robot keeps standing") {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{5000, 0})));
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
    b.advance_ms(200);
    proto::Frame stop;
    REQUIRE(proto::encode_empty(proto::kStop, stop, 0));
    const size_t before = b.frames.size();
    const proto::Frame first = b.request(stop, uint8_t{90});
    REQUIRE(is_ack(first));
    b.advance_ms(100);
    REQUIRE(b.of_type(proto::kTrialDone, before).size() == 1);
    const proto::Frame again = b.request(stop, uint8_t{90});
    CHECK(same_frame(again, first));
    b.advance_ms(100);
    // Executed again, this STOP would have released the safe pose: the board would be idle.
    CHECK(state(b) == kHolding);
    CHECK(b.board.servos().commanded_us(0) != 0);
    CHECK(b.of_type(proto::kTrialDone, before).size() == 1);
    // The next STOP (a new seq) does release it.
    REQUIRE(is_ack(b.request(stop, uint8_t{91})));
    CHECK(state(b) == kIdle);
}

TEST_CASE("a retransmitted START_TRIAL is not run twice, and keeps the trial alive as link activity") {
    Board b;  // failsafe 500 ms
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    proto::Frame start;
    REQUIRE(proto::encode(proto::StartTrialWire{7, 1}, start, 0));
    const proto::Frame first = b.request(start, uint8_t{77});
    REQUIRE(is_ack(first));
    const size_t from = b.frames.size();
    // Only the retransmission for 3 s (six failsafe timeouts): each is answered with the ACK
    // (run again, START_TRIAL would be NACKed wrong_state) and each counts as link activity.
    for (int i = 0; i < 15; ++i) {
        b.advance_ms(200);
        CHECK(same_frame(b.request(start, uint8_t{77}), first));
    }
    CHECK(b.of_type(proto::kTrialDone, from).empty());
    CHECK(state(b) == kRunning);
    // The same START_TRIAL under a new seq is a new command: refused while the trial runs.
    CHECK(nack_of(b.request(start, uint8_t{78})).code == static_cast<uint8_t>(proto::NackCode::wrong_state));
}

TEST_CASE("a resent read-only command is answered from the current state") {
    Board b;
    proto::Frame ping = frame_of(proto::kPing, {1, 2, 3});
    const proto::Frame p1 = b.request(ping, uint8_t{41});
    b.advance_ms(300);
    const proto::Frame p2 = b.request(ping, uint8_t{41});
    proto::PingAckWire a1{}, a2{};
    REQUIRE(proto::decode_ack(p1, a1));
    REQUIRE(proto::decode_ack(p2, a2));
    CHECK(p2.seq == 41);
    CHECK(a2.len == 3);
    CHECK(std::memcmp(a2.echo, a1.echo, 3) == 0);
    CHECK(uint32_t(a2.uptime_ms) >= a1.uptime_ms + 300);  // the current uptime, not the first reply's
    // GET_STATUS resent during a trial: the state and uptime of now.
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    proto::Frame get_status;
    REQUIRE(proto::encode_empty(proto::kGetStatus, get_status, 0));
    proto::StatusWire s1{}, s2{};
    REQUIRE(proto::decode_ack(b.request(get_status, uint8_t{50}), s1));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{1, 1})));
    // (START_TRIAL came between: the next GET_STATUS with seq 50 is a new command; its own
    // retransmission is the case here.)
    REQUIRE(proto::decode_ack(b.request(get_status, uint8_t{51}), s1));
    b.advance_ms(100);
    REQUIRE(proto::decode_ack(b.request(get_status, uint8_t{51}), s2));
    CHECK(s1.state == kRunning);
    CHECK(s2.state == kRunning);
    CHECK(uint32_t(s2.uptime_ms) >= s1.uptime_ms + 100);
    CHECK(uint16_t(s2.rx_frames_ok) == s1.rx_frames_ok + 1);  // the retransmission is a good frame too
}

TEST_CASE("a command that reuses the seq with another body is a new command and is executed") {
    Board b;
    // PING: the new body is echoed.
    REQUIRE(is_ack(b.request(frame_of(proto::kPing, {7}), uint8_t{5})));
    proto::PingAckWire a{};
    REQUIRE(proto::decode_ack(b.request(frame_of(proto::kPing, {8, 9}), uint8_t{5}), a));
    CHECK(a.len == 2);
    CHECK(a.echo[0] == 8);
    // SET_LINK_CONFIG with seq 6, then another one with seq 6 (a host that restarted): the second
    // one's failsafe is in force. 2000 ms: a trial silent for 1 s keeps running.
    proto::Frame lc;
    REQUIRE(proto::encode(proto::LinkConfigWire{200, 0}, lc, 0));
    REQUIRE(is_ack(b.request(lc, uint8_t{6})));
    REQUIRE(proto::encode(proto::LinkConfigWire{2000, 0}, lc, 0));
    REQUIRE(is_ack(b.request(lc, uint8_t{6})));
    REQUIRE(is_ack(b.cmd(gl::proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
    b.advance_ms(1000);
    CHECK(b.of_type(proto::kTrialDone).empty());
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    // HOLD_POSE with seq 9, then another pose with seq 9: the robot takes the second.
    proto::Frame pose = standing_pose();
    REQUIRE(is_ack(b.request(pose, uint8_t{9})));
    b.advance_ms(500);
    const uint16_t front_standing = b.board.servos().commanded_us(0);
    pose = standing_pose(1000);  // every foot 10 mm forward
    REQUIRE(is_ack(b.request(pose, uint8_t{9})));
    b.advance_ms(500);
    CHECK(b.board.servos().commanded_us(0) != front_standing);
}

TEST_CASE("the payload length is part of a command's identity, and a CRC collision is the residual") {
    Board b;
    // STOP (empty) executed with seq 12; then a STOP frame with seq 12, two payload bytes and the
    // very same CRC: not the same frame (another length), so executed: NACK bad_length.
    proto::Frame stop = frame_of(proto::kStop, {});
    stop.seq = 12;
    REQUIRE(is_ack(b.request(stop, uint8_t{12})));
    proto::Frame longer = frame_of(proto::kStop, {0, 0});
    longer.seq = 12;
    const auto collide = with_crc(longer, crc_of(stop));
    REQUIRE(collide.has_value());
    CHECK(nack_of(b.request(*collide, uint8_t{12})).code == static_cast<uint8_t>(proto::NackCode::bad_length));

    // Same type, seq and length, another payload, the same CRC: taken for a retransmission (the
    // 2^-16 residual of docs/protocol.md 3.2): the first reply comes back and nothing runs.
    proto::Frame lc;
    REQUIRE(proto::encode(proto::LinkConfigWire{0, 50}, lc, 13));  // failsafe 500 ms, telemetry 50 ms
    const proto::Frame first = b.request(lc, uint8_t{13});
    REQUIRE(is_ack(first));
    // A twin that would be ACKed too if it ran: a valid failsafe, and the telemetry period the
    // CRC leaves, valid and long enough to tell from 50 ms.
    std::optional<proto::Frame> twin;
    for (uint16_t fs = 1000; fs < 1100 && !twin; ++fs) {
        proto::Frame other;
        REQUIRE(proto::encode(proto::LinkConfigWire{fs, 0}, other, 13));
        twin = with_crc(other, crc_of(lc));
        if (twin) {
            const uint16_t period = static_cast<uint16_t>(twin->payload[2] | twin->payload[3] << 8);
            if (period < 200 || period > 10000) twin.reset();
        }
    }
    REQUIRE(twin.has_value());
    CHECK(same_frame(b.request(*twin, uint8_t{13}), first));
    // Its telemetry period was not applied: the 50 ms one still runs.
    const size_t from = b.frames.size();
    b.advance_ms(500);
    CHECK(b.of_type(proto::kTelemetry, from).size() >= 9);
}
