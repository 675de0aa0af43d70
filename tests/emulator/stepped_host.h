// A minimal host for the emulator tests: frames commands with the real protocol library, feeds
// received bytes through proto::FrameDecoder, and moves board time itself (stepped), so a
// whole exchange with the firmware runs faster than real time and cannot flake on a loaded
// machine.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "protocol/paper_gaits.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

namespace emu_test {

class SteppedHost {
public:
    using Send = std::function<void(const std::vector<uint8_t>&)>;
    using Receive = std::function<std::vector<uint8_t>()>;
    using Step = std::function<void(uint64_t us)>;  // advances board time

    SteppedHost(Send send, Receive receive, Step step)
        : send_(std::move(send)), receive_(std::move(receive)), step_(std::move(step)) {}

    uint8_t next_seq() { return seq_++; }

    void send_frame(const gl::proto::Frame& f) {
        uint8_t buf[gl::proto::kMaxEncodedFrame];
        const size_t n = gl::proto::encode_frame(f, buf, sizeof buf);
        send_(std::vector<uint8_t>(buf, buf + n));
    }
    void send_raw(const std::vector<uint8_t>& bytes) { send_(bytes); }

    // Steps time by step_us until a frame matching pred arrives or max_us has passed.
    // Every frame decoded on the way is kept in frames().
    bool wait_for(const std::function<bool(const gl::proto::Frame&)>& pred, uint64_t max_us,
                  gl::proto::Frame* out = nullptr, uint64_t step_us = 5000) {
        for (uint64_t waited = 0; waited <= max_us; waited += step_us) {
            for (uint8_t b : receive_()) {
                gl::proto::Frame f;
                if (decoder_.push(b, f) == gl::proto::FrameDecoder::Result::frame) {
                    frames_.push_back(f);
                    if (!matched_ && pred(f)) {
                        matched_ = true;
                        if (out) *out = f;
                    }
                }
            }
            if (matched_) {
                matched_ = false;
                return true;
            }
            step_(step_us);
        }
        return false;
    }
    bool wait_type(uint8_t type, uint64_t max_us, gl::proto::Frame* out = nullptr) {
        return wait_for([type](const gl::proto::Frame& f) { return f.type == type; }, max_us, out);
    }
    // Sends a command and waits for its ACK or NACK (same seq).
    bool command(gl::proto::Frame f, gl::proto::Frame* reply, uint64_t max_us = 200000) {
        send_frame(f);
        const uint8_t seq = f.seq;
        return wait_for(
            [seq](const gl::proto::Frame& r) {
                return (r.type == gl::proto::kAck || r.type == gl::proto::kNack) && r.seq == seq;
            },
            max_us, reply);
    }

    std::vector<gl::proto::Frame>& frames() { return frames_; }
    const gl::proto::FrameDecoder::Stats& stats() const { return decoder_.stats(); }
    void step(uint64_t us) { step_(us); }

private:
    Send send_;
    Receive receive_;
    Step step_;
    gl::proto::FrameDecoder decoder_;
    std::vector<gl::proto::Frame> frames_;
    uint8_t seq_ = 1;
    bool matched_ = false;
};

}  // namespace emu_test
