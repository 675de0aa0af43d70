#include "protocol/frame.h"

#include <stddef.h>
#include <string.h>

#include "protocol/crc16.h"

namespace gl {
namespace proto {

static_assert(offsetof(Frame, seq) == 1, "the decoder's CRC covers type and seq as one piece");

size_t encode_frame(const Frame& f, uint8_t* out, size_t out_cap) {
    if (f.len > kMaxPayload) return 0;
    uint8_t raw[kMaxRawFrame];
    raw[0] = f.type;
    raw[1] = f.seq;
    memcpy(raw + kFrameHeaderSize, f.payload, f.len);
    const size_t body = kFrameHeaderSize + f.len;
    const uint16_t crc = crc16_ccitt(raw, body);
    raw[body] = static_cast<uint8_t>(crc & 0xFF);
    raw[body + 1] = static_cast<uint8_t>(crc >> 8);
    if (out_cap < 1) return 0;
    const size_t n = cobs_encode(raw, body + kFrameCrcSize, out, out_cap - 1);
    if (n == 0) return 0;
    out[n] = 0x00;
    return n + 1;
}

void FrameDecoder::reset() {
    memset(&stats_, 0, sizeof stats_);
    discard_partial();
}

void FrameDecoder::discard_partial() {
    raw_len_ = 0;
    block_left_ = 0;
    block_code_ = 0;
    receiving_ = false;
    overrun_ = false;
}

void FrameDecoder::append(uint8_t b) {
    if (raw_len_ >= kMaxRawFrame) {
        overrun_ = true;
        return;
    }
    const uint8_t i = raw_len_++;
    if (i == 0) {
        frame_.type = b;
    } else if (i == 1) {
        frame_.seq = b;
    } else if (i - kFrameHeaderSize < kMaxPayload) {
        frame_.payload[i - kFrameHeaderSize] = b;
    } else {
        tail_[i - kFrameHeaderSize - kMaxPayload] = b;
    }
}

uint8_t FrameDecoder::at(uint8_t i) const {
    if (i == 0) return frame_.type;
    if (i == 1) return frame_.seq;
    if (i - kFrameHeaderSize < kMaxPayload) return frame_.payload[i - kFrameHeaderSize];
    return tail_[i - kFrameHeaderSize - kMaxPayload];
}

FrameDecoder::Result FrameDecoder::push(uint8_t byte) {
    if (byte != 0x00) {
        receiving_ = true;
        if (overrun_) return Result::none;  // skipping to the next delimiter
        if (block_left_ == 0) {
            // A code byte. The previous block, unless it was full, stood for a zero.
            if (block_code_ != 0 && block_code_ != 0xFF) append(0x00);
            block_code_ = byte;
            block_left_ = static_cast<uint8_t>(byte - 1);
        } else {
            append(byte);
            --block_left_;
        }
        return Result::none;
    }

    // Delimiter: judge what arrived since the previous one.
    if (!receiving_) return Result::none;  // empty frame: an idle line or a flush byte
    Result result = Result::error;
    if (overrun_) {
        ++stats_.overruns;
    } else if (block_left_ != 0) {
        ++stats_.cobs_errors;  // the last block promised more bytes than arrived
    } else if (raw_len_ < kMinRawFrame) {
        ++stats_.length_errors;
    } else {
        const uint8_t len = static_cast<uint8_t>(raw_len_ - kFrameHeaderSize - kFrameCrcSize);
        const uint16_t got = static_cast<uint16_t>(at(static_cast<uint8_t>(raw_len_ - 2)) |
                                                   (at(static_cast<uint8_t>(raw_len_ - 1)) << 8));
        // type and seq are the Frame's first two bytes; the payload follows its len field.
        const uint16_t crc = crc16_ccitt(frame_.payload, len, crc16_ccitt(&frame_.type, kFrameHeaderSize));
        if (crc != got) {
            ++stats_.crc_errors;
        } else {
            frame_.len = len;
            ++stats_.frames;
            result = Result::frame;
        }
    }
    discard_partial();
    return result;
}

FrameDecoder::Result FrameDecoder::push(uint8_t byte, Frame& out) {
    const Result r = push(byte);
    if (r == Result::frame) {
        out.type = frame_.type;
        out.seq = frame_.seq;
        out.len = frame_.len;
        memcpy(out.payload, frame_.payload, frame_.len);
    }
    return r;
}

}  // namespace proto
}  // namespace gl
