#include "protocol/frame.h"

#include <stddef.h>
#include <string.h>

#include "protocol/compiler.h"
#include "protocol/crc16.h"

namespace gl {
namespace proto {

static_assert(offsetof(Frame, seq) == 1, "the decoder's CRC covers type and seq as one piece");
// FrameDecoder::at(): the decoded bytes are frame_'s bytes but len, then tail_. All members are
// bytes, so nothing pads them apart (checked on the decoder's own layout in at()).
static_assert(offsetof(Frame, len) == kFrameHeaderSize && offsetof(Frame, payload) == kFrameHeaderSize + 1 &&
                  sizeof(Frame) == kFrameHeaderSize + 1 + kMaxPayload,
              "decoded byte i >= 2 is at offset i + 1 of a Frame");

// COBS in place: the raw frame is written one byte into out, then every zero becomes the
// distance to the next zero (or the end), the first one going into out[0]. A frame is shorter
// than a full 254-byte block, so this is exactly cobs_encode's output and no block closes on its
// own; no copy of the raw frame is needed.
static_assert(kMaxRawFrame < 254, "a raw frame never fills a COBS block");
size_t encode_frame(const Frame& f, uint8_t* out, size_t out_cap) {
    if (f.len > kMaxPayload) return 0;
    const size_t raw = kFrameHeaderSize + f.len + kFrameCrcSize;
    if (out_cap < raw + 2) return 0;  // COBS adds one byte to a block this short, then the delimiter
    uint8_t* p = out + 1;
    memcpy(p, &f.type, kFrameHeaderSize);  // type and seq, the Frame's first two bytes
    memcpy(p + kFrameHeaderSize, f.payload, f.len);
    const uint16_t crc = crc16_ccitt(p, kFrameHeaderSize + f.len);
    uint8_t* end = p + kFrameHeaderSize + f.len;
    *end++ = static_cast<uint8_t>(crc & 0xFF);
    *end++ = static_cast<uint8_t>(crc >> 8);
    uint8_t* code = out;
    uint8_t dist = 1;  // p - code, kept as a byte (a frame is far shorter than 255)
    for (uint8_t i = static_cast<uint8_t>(raw); i != 0; --i, ++p, ++dist) {
        if (*p == 0) {
            *code = dist;
            code = p;
            dist = 0;
        }
    }
    *code = dist;
    *end = 0x00;
    return raw + 2;
}

void FrameDecoder::reset() {
    memset(&stats_, 0, sizeof stats_);
    discard_partial();
}

void FrameDecoder::discard_partial() {
    raw_len_ = 0;
    block_left_ = 0;
    block_code_ = 0;
    overrun_ = false;
}

uint8_t* FrameDecoder::at(uint8_t i) {
    static_assert(offsetof(FrameDecoder, tail_) == offsetof(FrameDecoder, frame_) + sizeof(Frame),
                  "tail_ continues frame_'s payload");
    return reinterpret_cast<uint8_t*>(this) + offsetof(FrameDecoder, frame_) + (i < kFrameHeaderSize ? i : i + 1);
}

uint16_t FrameDecoder::crc() const {
    // Decoded bytes len + 2 and len + 3, as at() places them.
    const uint8_t* c =
        reinterpret_cast<const uint8_t*>(this) + offsetof(FrameDecoder, frame_) + offsetof(Frame, payload) + frame_.len;
    return static_cast<uint16_t>(c[0] | (c[1] << 8));
}

// push()'s one call (both kinds of decoded byte, a block's implied zero and a data byte, go
// through it).
void FrameDecoder::append(uint8_t b) {
    if (raw_len_ >= kMaxRawFrame) {
        overrun_ = true;
        return;
    }
    *at(raw_len_++) = b;
}

// Out of line and not cloned: inlined into the firmware's poll loop (or specialised to the MCU's
// one decoder), every member access would be a 4-byte absolute address; through `this` each is a
// 2-byte displacement.
__attribute__((noinline)) GL_NOCLONE FrameDecoder::Result FrameDecoder::push(uint8_t byte) {
    if (byte != 0x00) {
        if (overrun_) return Result::none;  // skipping to the next delimiter
        uint8_t data = byte;
        if (block_left_ == 0) {
            // A code byte. The previous block, unless it was full, stood for a zero.
            const bool zero = block_code_ != 0 && block_code_ != 0xFF;
            block_code_ = byte;
            block_left_ = static_cast<uint8_t>(byte - 1);
            if (!zero) return Result::none;
            data = 0x00;
        } else {
            --block_left_;
        }
        append(data);  // one call site
        return Result::none;
    }

    // Delimiter: judge what arrived since the previous one; exactly one counter says how it went.
    if (block_code_ == 0) return Result::none;  // empty frame: an idle line or a flush byte
    Result result = Result::error;
    unsigned* count;
    if (overrun_) {
        count = &stats_.overruns;
    } else if (block_left_ != 0) {
        count = &stats_.cobs_errors;  // the last block promised more bytes than arrived
    } else if (raw_len_ < kMinRawFrame) {
        count = &stats_.length_errors;
    } else {
        const uint8_t len = static_cast<uint8_t>(raw_len_ - kFrameHeaderSize - kFrameCrcSize);
        const uint8_t* c = at(static_cast<uint8_t>(raw_len_ - kFrameCrcSize));
        const uint16_t got = static_cast<uint16_t>(c[0] | (c[1] << 8));
        // type and seq are the Frame's first two bytes; the payload follows its len field.
        const uint16_t crc = crc16_ccitt(frame_.payload, len, crc16_ccitt(&frame_.type, kFrameHeaderSize));
        if (crc != got) {
            count = &stats_.crc_errors;
        } else {
            frame_.len = len;
            count = &stats_.frames;
            result = Result::frame;
        }
    }
    ++*count;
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
