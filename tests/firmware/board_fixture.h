// An emulated board in stepped time plus a minimal host side that speaks the real protocol
// over the in-memory wire, so tests can send commands and inspect every frame the firmware sent.
#pragma once
#include <doctest/doctest.h>

#include <optional>
#include <vector>

#include "protocol/paper_gaits.h"
#include "emulated_board.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

namespace gl::test {

struct Board {
    explicit Board(const emu::EmulatorOptions& o = {}) : board(o) {
        board.boot();
        advance_ms(10);  // lets the boot messages cross the UART (at its line rate)
    }

    emu::EmulatedBoard board;
    proto::FrameDecoder decoder;
    std::vector<proto::Frame> frames;  // everything the firmware sent, in order
    uint8_t seq = 1;

    void collect() {
        proto::Frame f;
        for (uint8_t b : board.host_link()->host_read())
            if (decoder.push(b, f) == proto::FrameDecoder::Result::frame) frames.push_back(f);
    }
    void advance_ms(double ms) {
        board.advance_us(static_cast<uint64_t>(ms * 1000));
        collect();
    }
    void send_raw(const proto::Frame& f) {
        // Like the real host: a 0x00 first flushes whatever partial garbage the board holds.
        uint8_t buf[proto::kMaxEncodedFrame + 1] = {0};
        size_t n = proto::encode_frame(f, buf + 1, sizeof buf - 1);
        REQUIRE(n > 0);
        board.host_link()->host_write(buf, n + 1);
    }
    // Sends f with the next seq (or the given one) and returns the ACK/NACK answering it.
    proto::Frame request(proto::Frame f, std::optional<uint8_t> use_seq = std::nullopt) {
        f.seq = use_seq ? *use_seq : seq++;
        size_t before = frames.size();
        send_raw(f);
        for (int i = 0; i < 50; ++i) {
            advance_ms(1);
            for (size_t k = before; k < frames.size(); ++k)
                if ((frames[k].type == proto::kAck || frames[k].type == proto::kNack) && frames[k].seq == f.seq)
                    return frames[k];
        }
        FAIL("no reply to " << std::string(proto::type_name(f.type)));
        return {};
    }
    template <class M>
    proto::Frame cmd(const M& m) {
        proto::Frame f;
        REQUIRE(proto::encode(m, f, 0));
        return request(f);
    }
    proto::Frame cmd_empty(uint8_t type) {
        proto::Frame f;
        REQUIRE(proto::encode_empty(type, f, 0));
        return request(f);
    }
    std::vector<proto::Frame> of_type(uint8_t type, size_t from = 0) const {
        std::vector<proto::Frame> v;
        for (size_t i = from; i < frames.size(); ++i)
            if (frames[i].type == type) v.push_back(frames[i]);
        return v;
    }
};

inline bool is_ack(const proto::Frame& f) { return f.type == proto::kAck; }

// HOLD_POSE of every foot at the default stance point (x 0, y -80 mm): reachable with the
// default geometry and within every servo's limits.
inline proto::HoldPoseWire standing_feet() {
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        proto::hold_foot_x(p, leg) = 0;
        proto::hold_foot_y(p, leg) = -8000;
    }
    return p;
}

inline proto::NackWire nack_of(const proto::Frame& f) {
    proto::NackWire n{};
    REQUIRE(proto::decode(f, n));
    return n;
}

}  // namespace gl::test
