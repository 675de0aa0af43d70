// The codec as the firmware and the host link use it, for every message: the command decoder the
// firmware dispatches on (decode_command_index), the one encode call for device messages and ACK
// bodies (outgoing / outgoing_ack), typed decoders that refuse every other type and length, and
// write() / read() on buffers of every length. The lengths are the protocol table's
// (docs/protocol.md, section 5), written here as numbers.
#include <doctest/doctest.h>
#include <string.h>

#include "frame_helpers.h"
#include "sample_messages.h"

using namespace gl::proto;
using namespace gl::proto::testing;

namespace {

struct Lengths {
    uint8_t type;
    uint8_t min, max;  // payload length range
};
// Every command, in the catalogue's order.
constexpr Lengths kCommandLengths[] = {
    {kHelloRequest, 0, 0},  {kPing, 0, 16},         {kSetGait, 24, 24},
    {kGetGait, 0, 0},       {kSetServoCal, 12, 12}, {kGetServoCal, 1, 1},
    {kSetGeometry, 20, 20}, {kGetGeometry, 0, 0},   {kSaveCalibration, 0, 0},
    {kSetLinkConfig, 4, 4}, {kHoldPose, 19, 19},    {kStartTrial, 3, 3},
    {kStop, 0, 0},          {kGetStatus, 0, 0},     {kGetTrialResult, 0, 0},
    {kClearFault, 0, 0},    {kSetSteering, 2, 2},   {kLimp, 0, 0},
};

template <class T>
void fill(T& x, uint8_t b) {
    memset(static_cast<void*>(&x), b, sizeof x);
}
template <class T>
bool all_bytes(const T& x, uint8_t b) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(&x);
    for (size_t i = 0; i < sizeof x; ++i)
        if (p[i] != b) return false;
    return true;
}
template <class T>
bool same_bytes(const T& a, const T& b) {  // the wire structs have no padding
    return memcmp(&a, &b, sizeof a) == 0;
}

// The sample frame of a command type (samples::all_frames() holds one of each).
Frame sample_command(uint8_t type) {
    for (const Frame& f : samples::all_frames())
        if (f.type == type) return f;
    FAIL("no sample frame of this command type");
    return Frame{};
}

// The member of b that type names, encoded again as that command.
Frame reencode(uint8_t type, const CommandBody& b, uint8_t seq) {
    Frame f{};
    bool ok = false;
    switch (type) {
    case kPing: ok = encode(b.ping, f, seq); break;
    case kSetGait: ok = encode(b.gait, f, seq); break;
    case kSetServoCal: ok = encode(b.servo_cal, f, seq); break;
    case kGetServoCal: ok = encode(b.servo_index, f, seq); break;
    case kSetGeometry: ok = encode(b.geometry, f, seq); break;
    case kSetLinkConfig: ok = encode(b.link_config, f, seq); break;
    case kHoldPose: ok = encode(b.hold_pose, f, seq); break;
    case kStartTrial: ok = encode(b.start_trial, f, seq); break;
    case kSetSteering: ok = encode(b.steering, f, seq); break;
    default: ok = encode_empty(type, f, seq); break;
    }
    REQUIRE(ok);
    return f;
}

// The typed decoder of a command type (decode(f, x) for its body, decode_empty without one).
bool typed_decode(uint8_t type, const Frame& f) {
    CommandBody b;
    switch (type) {
    case kPing: return decode(f, b.ping);
    case kSetGait: return decode(f, b.gait);
    case kSetServoCal: return decode(f, b.servo_cal);
    case kGetServoCal: return decode(f, b.servo_index);
    case kSetGeometry: return decode(f, b.geometry);
    case kSetLinkConfig: return decode(f, b.link_config);
    case kHoldPose: return decode(f, b.hold_pose);
    case kStartTrial: return decode(f, b.start_trial);
    case kSetSteering: return decode(f, b.steering);
    default: return decode_empty(f, type);
    }
}

// decode(f, y) or decode_ack(f, y), encode(y, f, seq) or encode_ack(y, f, seq).
template <bool kAck, class T>
bool decode_as(const Frame& f, T& y) {
    if constexpr (kAck) return decode_ack(f, y);
    else return decode(f, y);
}
template <bool kAck, class T>
Frame encode_as(const T& y, uint8_t seq) {
    Frame f{};
    bool ok = false;
    if constexpr (kAck) ok = encode_ack(y, f, seq);
    else ok = encode(y, f, seq);
    REQUIRE(ok);
    return f;
}

// f decodes back to the message it was encoded from; the same frame with every other payload
// length, another frame type, or (an ACK) another acked command is refused, y untouched.
template <class T, bool kAck>
void check_refusals(const Frame& f, uint8_t min_body, uint8_t max_body) {
    const uint8_t at = kAck ? 1 : 0;
    T y;
    fill(y, 0xA5);
    REQUIRE(decode_as<kAck>(f, y));
    CHECK(same_frame(encode_as<kAck>(y, f.seq), f));
    for (int len = 0; len <= kMaxPayload; ++len) {
        CAPTURE(len);
        Frame g = f;
        g.len = static_cast<uint8_t>(len);
        fill(y, 0xA5);
        const bool in_range = len >= at + min_body && len <= at + max_body;
        CHECK(decode_as<kAck>(g, y) == in_range);
        if (!in_range) CHECK(all_bytes(y, 0xA5));
    }
    for (int t = 0; t < 256; ++t) {
        if (t == f.type) continue;
        Frame g = f;
        g.type = static_cast<uint8_t>(t);
        fill(y, 0xA5);
        CHECK_FALSE(decode_as<kAck>(g, y));
        CHECK(all_bytes(y, 0xA5));
    }
    if constexpr (kAck) {
        for (int c = 0; c < 256; ++c) {
            if (c == f.payload[0]) continue;
            Frame g = f;
            g.payload[0] = static_cast<uint8_t>(c);
            fill(y, 0xA5);
            CHECK_FALSE(decode_ack(g, y));
            CHECK(all_bytes(y, 0xA5));
        }
    }
}

template <class T>
void check_message(const T& x, uint8_t type, uint8_t len) {
    CAPTURE(int(type));
    Frame a{}, b{};
    REQUIRE(encode(x, a, 7));
    REQUIRE(encode(outgoing(x), b, 7));
    CHECK(same_frame(a, b));
    CHECK(a.type == type);
    CHECK(a.len == len);
    check_refusals<T, false>(a, len, len);
}

template <class T>
void check_ack(const T& x, uint8_t acked, uint8_t min_body, uint8_t max_body) {
    CAPTURE(int(acked));
    Frame a{}, b{};
    REQUIRE(encode_ack(x, a, 9));
    REQUIRE(encode(outgoing_ack(x), b, 9));
    CHECK(same_frame(a, b));
    CHECK(a.type == kAck);
    CHECK(a.payload[0] == acked);
    check_refusals<T, true>(a, min_body, max_body);
}

// write() and read() of x, whose body is `body` (fixed bytes, then an echo when echo is set).
template <class T>
void check_write_read(const T& x, const Bytes& body, uint8_t fixed, bool echo) {
    CAPTURE(body.size());
    uint8_t buf[kMaxPayload + 1];
    Writer w0(buf, sizeof buf);
    write(w0, x);
    REQUIRE(w0.ok());
    REQUIRE(w0.size() == body.size());
    CHECK(Bytes(buf, buf + w0.size()) == body);
    for (size_t cap = 0; cap < body.size(); ++cap) {  // no room: nothing written
        CAPTURE(cap);
        memset(buf, 0xEE, sizeof buf);
        Writer w(buf, cap);
        write(w, x);
        CHECK_FALSE(w.ok());
        CHECK(w.size() == 0);
        CHECK(buf[0] == 0xEE);
    }
    // The body, then bytes that are not part of it.
    uint8_t src[kMaxPayload + 2];
    memset(src, 0x3C, sizeof src);
    memcpy(src, body.data(), body.size());
    const size_t longest = echo ? fixed + kPingMaxEcho : fixed;
    for (size_t len = 0; len <= longest + 1; ++len) {
        CAPTURE(len);
        T y;
        fill(y, 0xA5);
        Reader r(src, len);
        const bool ok = read(r, y);
        if (len < fixed) {  // ran short: the Reader fails, y untouched
            CHECK_FALSE(ok);
            CHECK_FALSE(r.ok());
            CHECK(all_bytes(y, 0xA5));
        } else if (!echo) {  // the fixed bytes; what follows is the caller's (at_end)
            REQUIRE(ok);
            CHECK(r.remaining() == len - fixed);
            CHECK(same_bytes(y, x));
        } else if (len <= longest) {  // the rest is the echo
            REQUIRE(ok);
            CHECK(r.at_end());
            const uint8_t* p = reinterpret_cast<const uint8_t*>(&y);
            CHECK(memcmp(p, src, fixed) == 0);
            CHECK(p[fixed] == len - fixed);
            CHECK(memcmp(p + fixed + 1, src + fixed, len - fixed) == 0);
        } else {  // an echo longer than the protocol allows
            CHECK_FALSE(ok);
            CHECK(all_bytes(y, 0xA5));
        }
    }
}

Bytes body_of(const Frame& f, uint8_t at) { return Bytes(f.payload + at, f.payload + f.len); }
template <class T>
Bytes message_body(const T& x) {
    Frame f{};
    REQUIRE(encode(x, f, 1));
    return body_of(f, 0);
}
template <class T>
Bytes ack_body(const T& x) {
    Frame f{};
    REQUIRE(encode_ack(x, f, 1));
    return body_of(f, 1);
}

}  // namespace

TEST_CASE("decode_command_index decodes every command at its length and refuses every other length") {
    REQUIRE(kCommandCount == sizeof kCommandLengths / sizeof kCommandLengths[0]);
    for (uint8_t row = 0; row < kCommandCount; ++row) {
        const Lengths& c = kCommandLengths[row];
        CAPTURE(int(c.type));
        CHECK(command_index(c.type) == row);
        const Frame sample = sample_command(c.type);
        CommandBody body;
        fill(body, 0xA5);
        REQUIRE(decode_command_index(sample, body) == row);
        CHECK(same_frame(reencode(c.type, body, sample.seq), sample));
        CHECK(decode_command_status(sample, body) == CommandDecode::decoded);
        CHECK(decode_command(sample, body));
        CHECK(typed_decode(c.type, sample));
        for (int len = 0; len <= kMaxPayload; ++len) {
            CAPTURE(len);
            Frame f = make_frame(c.type, 3, Bytes(static_cast<size_t>(len), 0));
            memcpy(f.payload, sample.payload, sample.len);  // the sample's bytes, then zeros
            fill(body, 0xA5);
            const uint8_t i = decode_command_index(f, body);
            CHECK(typed_decode(c.type, f) == (len >= c.min && len <= c.max));
            if (len < c.min || len > c.max) {
                CHECK(i == kBadLength);
                CHECK(all_bytes(body, 0xA5));
                CHECK(decode_command_status(f, body) == CommandDecode::bad_length);
                CHECK_FALSE(decode_command(f, body));
                CHECK(all_bytes(body, 0xA5));
                continue;
            }
            REQUIRE(i == row);
            if (c.type == kPing) {  // any echo length: the frame's bytes
                CHECK(body.ping.len == len);
                CHECK(memcmp(body.ping.echo, f.payload, static_cast<size_t>(len)) == 0);
            }
            CHECK(same_frame(reencode(c.type, body, f.seq), f));
        }
    }
}

TEST_CASE("decode_command_index refuses every type that is not a command, body untouched") {
    int commands = 0;
    for (int t = 0; t < 256; ++t) {
        CAPTURE(t);
        bool listed = false;
        for (const Lengths& c : kCommandLengths) listed = listed || c.type == t;
        commands += listed;
        CHECK(is_command(static_cast<uint8_t>(t)) == listed);
        for (size_t len : {size_t{0}, size_t{24}}) {
            const Frame f = make_frame(static_cast<uint8_t>(t), 1, Bytes(len, 0x11));
            CommandBody body;
            fill(body, 0xA5);
            const uint8_t i = decode_command_index(f, body);
            if (listed) {
                CHECK(i != kNotCommand);
                continue;
            }
            CHECK(i == kNotCommand);
            CHECK(command_index(static_cast<uint8_t>(t)) == kNotCommand);
            CHECK(decode_command_status(f, body) == CommandDecode::not_command);
            CHECK(all_bytes(body, 0xA5));
        }
    }
    CHECK(commands == 18);
}

TEST_CASE("device messages: outgoing(x) encodes as encode(x), every other length or type refused") {
    check_message(samples::hello(), kHello, 13);
    check_message(samples::telemetry(), kTelemetry, 37);
    check_message(samples::trial_done(), kTrialDone, 17);
    check_message(samples::event(), kEvent, 4);
    Frame f{};
    REQUIRE(encode(samples::nack(), f, 7));
    CHECK(f.len == 3);
    check_refusals<NackWire, false>(f, 3, 3);
    Frame g{};
    REQUIRE(encode_nack(kSetGait, NackCode::bad_parameter, param_duty(1), g, 7));
    CHECK(same_frame(f, g));
}

TEST_CASE("typed ACKs: outgoing_ack(x) encodes as encode_ack(x), another command, length or type refused") {
    check_ack(samples::hello(), kHelloRequest, 13, 13);
    check_ack(samples::ping_ack(), kPing, 4, 4 + 16);
    check_ack(gl::proto::paper_active_gait_wire(), kGetGait, 24, 24);
    check_ack(samples::servo_cal(), kGetServoCal, 12, 12);
    check_ack(samples::geometry(), kGetGeometry, 20, 20);
    check_ack(samples::status(), kGetStatus, 10, 10);
    check_ack(samples::trial_done(), kGetTrialResult, 17, 17);
}

TEST_CASE("an echo longer than 16 bytes is neither encoded nor decoded") {
    PingAckWire a = samples::ping_ack();
    a.len = kPingMaxEcho + 1;
    Frame f{};
    CHECK_FALSE(encode_ack(a, f, 1));
    CHECK_FALSE(encode(outgoing_ack(a), f, 1));
    uint8_t buf[kMaxPayload];
    Writer w(buf, sizeof buf);
    write(w, a);
    CHECK_FALSE(w.ok());
    CHECK(w.size() == 0);

    Bytes body = {kPing, 0xEF, 0xBE, 0xAD, 0xDE};
    body.resize(1 + 4 + kPingMaxEcho + 1, 0x42);
    PingAckWire y;
    fill(y, 0xA5);
    CHECK_FALSE(decode_ack(make_frame(kAck, 1, body), y));
    CHECK(all_bytes(y, 0xA5));
    body.pop_back();
    REQUIRE(decode_ack(make_frame(kAck, 1, body), y));
    CHECK(uint32_t(y.uptime_ms) == 0xDEADBEEFu);
    CHECK(y.len == kPingMaxEcho);
    CHECK(y.echo[kPingMaxEcho - 1] == 0x42);
}

TEST_CASE("write() and read() copy a whole body or nothing, on buffers of every length") {
    check_write_read(gl::proto::paper_active_gait_wire(), message_body(gl::proto::paper_active_gait_wire()), 24, false);
    check_write_read(samples::servo_cal(), message_body(samples::servo_cal()), 12, false);
    check_write_read(ServoIndexWire{8}, message_body(ServoIndexWire{8}), 1, false);
    check_write_read(samples::geometry(), message_body(samples::geometry()), 20, false);
    check_write_read(samples::link_config(), message_body(samples::link_config()), 4, false);
    check_write_read(samples::hold_pose(), message_body(samples::hold_pose()), 19, false);
    check_write_read(samples::start_trial(), message_body(samples::start_trial()), 3, false);
    check_write_read(samples::steering(), message_body(samples::steering()), 2, false);
    check_write_read(samples::status(), ack_body(samples::status()), 10, false);
    check_write_read(samples::ping(), message_body(samples::ping()), 0, true);
    check_write_read(samples::ping_ack(), ack_body(samples::ping_ack()), 4, true);
    check_write_read(samples::hello(), message_body(samples::hello()), 13, false);
    check_write_read(samples::telemetry(), message_body(samples::telemetry()), 37, false);
    check_write_read(samples::trial_done(), message_body(samples::trial_done()), 17, false);
    check_write_read(samples::event(), message_body(samples::event()), 4, false);
    check_write_read(samples::nack(), message_body(samples::nack()), 3, false);
}

TEST_CASE("HOLD_POSE accessors name value[]: foot x and y of leg i at 2i and 2i + 1, the back at 8") {
    HoldPoseWire h{};
    for (uint8_t leg = 0; leg < 4; ++leg) {
        hold_foot_x(h, leg) = static_cast<int16_t>(100 + leg);
        hold_foot_y(h, leg) = static_cast<int16_t>(-200 - leg);
    }
    hold_back(h) = -32768;
    const int16_t expect[9] = {100, -200, 101, -201, 102, -202, 103, -203, -32768};
    for (int i = 0; i < 9; ++i) CHECK(int16_t(h.value[i]) == expect[i]);
    CHECK(hold_foot_y(h, 3) == -203);
    const int16_t back = hold_back(h);
    CHECK(back == -32768);
}
