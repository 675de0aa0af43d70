// Helpers for the frame tests: encoding to byte vectors, feeding a decoder, comparing frames.
#pragma once
#include <doctest/doctest.h>
#include <string.h>

#include <vector>

#include "protocol/frame.h"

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

}  // namespace gl::proto::testing
