// Helpers for the frame tests: encoding to byte vectors, feeding a decoder, comparing frames, and
// the frames the conformance tests (emulator and HIL) send with the seq each test chooses: any
// message encoded with seq 0, a payload-less command, a HOLD_POSE of the standing angles.
#pragma once
#include <doctest/doctest.h>
#include <string.h>

#include <vector>

#include "protocol/frame.h"
#include "protocol/messages.h"

namespace gl::proto::testing {

using Bytes = std::vector<uint8_t>;

inline bool same_frame(const Frame& a, const Frame& b) {
    return a.type == b.type && a.seq == b.seq && a.len == b.len && memcmp(a.payload, b.payload, a.len) == 0;
}

inline Bytes wire(const Frame& f) {
    Bytes out(kMaxEncodedFrame);
    const size_t n = encode_frame(f, out.data(), out.size());
    REQUIRE(n > 0);
    out.resize(n);
    return out;
}

// Feeds all bytes; returns every frame delivered.
inline std::vector<Frame> feed(FrameDecoder& d, const Bytes& bytes) {
    std::vector<Frame> got;
    for (uint8_t b : bytes) {
        Frame f{};
        if (d.push(b, f) == FrameDecoder::Result::frame) got.push_back(f);
    }
    return got;
}

inline Frame make_frame(uint8_t type, uint8_t seq, const Bytes& payload) {
    Frame f{};
    f.type = type;
    f.seq = seq;
    f.len = static_cast<uint8_t>(payload.size());
    if (!payload.empty()) memcpy(f.payload, payload.data(), payload.size());
    return f;
}

template <class M>
Frame encoded(const M& m) {
    Frame f;
    REQUIRE(encode(m, f, 0));
    return f;
}

inline Frame empty(uint8_t type) {
    Frame f;
    REQUIRE(encode_empty(type, f, 0));
    return f;
}

inline bool is_ack(const Frame& f) { return f.type == kAck; }

// HOLD_POSE in servo angles: the default calibration's zeros (the standing pose's joint angles),
// the back as given.
inline HoldPoseWire standing_angles(int16_t back_cdeg) {
    HoldPoseWire p{};
    p.mode = kHoldServoAngles;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        p.value[2 * leg] = -4634;
        p.value[2 * leg + 1] = -13366;
    }
    p.value[8] = back_cdeg;
    return p;
}

}  // namespace gl::proto::testing
