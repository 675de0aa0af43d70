// Frames built the way a test needs them: any message encoded with seq 0 (the test sets the seq
// it wants when it sends), a payload-less command, and whether a reply is an ACK. Shared by the
// emulator's and the HIL suite's conformance tests, which send raw frames with chosen seqs.
#pragma once
#include <doctest/doctest.h>

#include <cstdint>

#include "protocol/frame.h"
#include "protocol/messages.h"

namespace gl::proto_test {

template <class M>
proto::Frame encoded(const M& m) {
    proto::Frame f;
    REQUIRE(proto::encode(m, f, 0));
    return f;
}

inline proto::Frame empty(uint8_t type) {
    proto::Frame f;
    REQUIRE(proto::encode_empty(type, f, 0));
    return f;
}

inline bool is_ack(const proto::Frame& f) { return f.type == proto::kAck; }

}  // namespace gl::proto_test
