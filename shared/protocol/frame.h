// Framing: raw frame = [type u8][seq u8][payload 0..kMaxPayload][crc16 u16 LE], where the CRC
// (CRC-16/CCITT-FALSE) covers type, seq and payload. The raw frame is COBS-encoded and followed
// by one 0x00 delimiter. See docs/protocol.md.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "protocol/cobs.h"

namespace gl {
namespace proto {

// 48: the largest body (TELEMETRY, 37 bytes; an ACK carries at most 1 + 20) with room to grow,
// small enough that the firmware's receive buffer, command and reply frames fit a 2 KB MCU.
constexpr uint8_t kMaxPayload = 48;
constexpr size_t kFrameHeaderSize = 2;  // type, seq
constexpr size_t kFrameCrcSize = 2;
constexpr size_t kMinRawFrame = kFrameHeaderSize + kFrameCrcSize;
constexpr size_t kMaxRawFrame = kFrameHeaderSize + kMaxPayload + kFrameCrcSize;
// Largest number of bytes one frame occupies on the wire, delimiter included.
constexpr size_t kMaxEncodedFrame = cobs_max_encoded(kMaxRawFrame) + 1;

struct Frame {
    uint8_t type;
    uint8_t seq;
    uint8_t len;  // payload length, 0..kMaxPayload
    uint8_t payload[kMaxPayload];
};

// Writes the COBS-encoded frame and its 0x00 delimiter into out. Returns the total number of
// bytes written, or 0 when f.len > kMaxPayload or out_cap is too small (kMaxEncodedFrame always
// suffices).
size_t encode_frame(const Frame& f, uint8_t* out, size_t out_cap);

// Streaming decoder with a fixed buffer, fed one received byte at a time. It resynchronises on
// every 0x00, so line noise costs at most the frame it garbles. Bytes are COBS-decoded as they
// arrive straight into a Frame (plus two bytes for the CRC), so a receiver needs no second copy
// of the frame: an MCU can execute the command from frame() in place.
class FrameDecoder {
public:
    enum class Result : uint8_t { none, frame, error };
    // The platform's natural unsigned: 32 bits on the host, 16 on the AVR (2 KB of RAM; the
    // firmware keeps its own 16-bit frame counters for STATUS anyway).
    struct Stats {
        unsigned frames;         // good frames delivered
        unsigned crc_errors;     // well-formed COBS, wrong CRC
        unsigned cobs_errors;    // a COBS block ran past the delimiter
        unsigned length_errors;  // shorter than type + seq + crc
        unsigned overruns;       // longer than kMaxRawFrame: discarded up to the next delimiter
    };

    // What reset() leaves; constexpr, so that a static decoder (the MCU's) is zero bytes in .bss
    // rather than start-up code.
    constexpr FrameDecoder()
        : frame_{}, tail_{}, raw_len_(0), block_left_(0), block_code_(0), overrun_(false), stats_{} {}

    // Feeds one byte. Returns Result::frame when this byte is the delimiter of a good frame (then
    // frame() holds it until the next push), Result::error when it is the delimiter of a bad one
    // (see stats() for why), otherwise Result::none. Empty frames (consecutive delimiters) are
    // ignored silently, so a sender may put an extra 0x00 before a frame to flush a receiver's
    // partial garbage.
    Result push(uint8_t byte);
    // The same, copying a good frame into out (out is written only when Result::frame is
    // returned).
    Result push(uint8_t byte, Frame& out);
    // The last good frame; valid after push() returned Result::frame, until the next push.
    const Frame& frame() const { return frame_; }
    // The same frame, writable: a receiver may build its reply in it once it has read the
    // command (the next push starts overwriting it).
    Frame& frame() { return frame_; }
    // The CRC the last good frame arrived with (it follows the payload in the buffer): with
    // type, seq and len it tells a retransmission of a frame from a new one without a copy of
    // the payload. Valid after push() returned Result::frame, until the next push or until a
    // reply built in frame() overwrites it.
    uint16_t crc() const;

    const Stats& stats() const { return stats_; }

    // Drops any partial frame and zeroes the statistics (e.g. when the port is reopened).
    void reset();
    // Drops any partial frame but keeps the statistics.
    void discard_partial();

private:
    void append(uint8_t b);
    // Where decoded byte i of the current frame goes: type and seq are frame_'s first two bytes,
    // the payload (and the CRC after it, in tail_ for a longest frame) follows frame_.len.
    // (Addressed as this object's bytes: the CRC of a longest frame lies beyond frame_.)
    uint8_t* at(uint8_t i);

    Frame frame_;  // decoded bytes 0, 1 and 2.. (type, seq, payload); len set when whole
    // Right after frame_: decoded bytes beyond a full payload (written through at(), never by
    // name, which clang would take for an unused field).
#if defined(__clang__)
    __attribute__((unused))
#endif
    uint8_t tail_[kFrameCrcSize];
    uint8_t raw_len_;     // decoded bytes so far
    uint8_t block_left_;  // data bytes still expected in the current COBS block
    // Code byte of the current block, 0 before the first: non-zero from the first byte after a
    // delimiter on (that byte is a code byte), so it also says whether any byte arrived.
    uint8_t block_code_;
    bool overrun_;
    Stats stats_;
};

}  // namespace proto
}  // namespace gl
