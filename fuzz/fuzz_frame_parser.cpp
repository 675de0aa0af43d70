// libFuzzer target for the protocol's receive path: the streaming FrameDecoder, COBS and every
// message decoder. Besides the sanitizers' checks it asserts the properties a client relies on:
//  - a delivered frame is within limits and re-encodes to itself (encode_frame o decode = id);
//  - every successful decode(frame, x) re-encodes to exactly that frame (decode is the inverse
//    of encode on its domain: no field is lost, no length is accepted loosely);
//  - the decoder's statistics count exactly the frames and errors it reported.
// The input is used twice: as a byte stream off the wire, and directly as a raw frame
// (type, seq, payload), so the message decoders are reached without having to forge a CRC.
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "protocol/cobs.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

using namespace gl::proto;

namespace {

[[noreturn]] void fail(const char* what, const Frame& f) {
    fprintf(stderr, "fuzz_frame_parser: %s (type 0x%02x %s, seq %u, len %u)\n", what, f.type, type_name(f.type), f.seq,
            f.len);
    abort();
}

bool same(const Frame& a, const Frame& b) {
    return a.type == b.type && a.seq == b.seq && a.len == b.len && memcmp(a.payload, b.payload, a.len) == 0;
}

template <class T>
void check_message(const Frame& f) {
    T x;
    if (!decode(f, x)) return;
    Frame g{};
    if (!encode(x, g, f.seq)) fail("decoded message does not re-encode", f);
    if (!same(f, g)) fail("decoded message re-encodes differently", f);
}

template <class T>
void check_ack(const Frame& f) {
    T x;
    if (!decode_ack(f, x)) return;
    Frame g{};
    if (!encode_ack(x, g, f.seq)) fail("decoded ACK body does not re-encode", f);
    if (!same(f, g)) fail("decoded ACK body re-encodes differently", f);
}

void check_decoders(const Frame& f) {
    check_message<HelloRequest>(f);
    check_message<PingWire>(f);
    check_message<GaitWire>(f);
    check_message<GetGait>(f);
    check_message<ServoCalWire>(f);
    check_message<ServoIndexWire>(f);
    check_message<GeometryWire>(f);
    check_message<GetGeometry>(f);
    check_message<SaveCalibration>(f);
    check_message<LinkConfigWire>(f);
    check_message<HoldPoseWire>(f);
    check_message<StartTrialWire>(f);
    check_message<Stop>(f);
    check_message<GetStatus>(f);
    check_message<GetTrialResult>(f);
    check_message<ClearFault>(f);
    check_message<HelloBody>(f);
    check_message<TelemetryWire>(f);
    check_message<TrialDoneWire>(f);
    check_message<EventWire>(f);
    check_message<NackWire>(f);
    check_ack<HelloBody>(f);
    check_ack<PingAckWire>(f);
    check_ack<GaitWire>(f);
    check_ack<ServoCalWire>(f);
    check_ack<GeometryWire>(f);
    check_ack<StatusWire>(f);
    check_ack<TrialDoneWire>(f);

    uint8_t acked = 0;
    const uint8_t* body = nullptr;
    uint8_t body_len = 0;
    if (decode_ack(f, acked, body, body_len)) {
        Frame g{};
        if (!encode_ack(acked, body, body_len, g, f.seq) || !same(f, g)) fail("raw ACK round trip", f);
    }
    if (decode_empty(f, f.type) && f.len != 0) fail("decode_empty accepted a payload", f);

    // The log helpers must return a string for any value.
    const uint8_t v = f.len ? f.payload[0] : f.seq;
    if (!type_name(f.type) || !nack_name(v) || !event_name(v) || !end_reason_name(v) || !state_name(v) ||
        !reset_cause_name(v) || !param_name(v)) {
        fail("a name function returned null", f);
    }
}

void check_stream(const uint8_t* data, size_t size) {
    FrameDecoder d;
    uint32_t frames = 0;
    uint32_t errors = 0;
    for (size_t i = 0; i < size; ++i) {
        Frame f;
        const FrameDecoder::Result r = d.push(data[i], f);
        if (r == FrameDecoder::Result::error) ++errors;
        if (r != FrameDecoder::Result::frame) continue;
        ++frames;
        if (f.len > kMaxPayload) fail("delivered frame longer than kMaxPayload", f);
        // Re-encode and decode again: must give the same frame.
        uint8_t wire[kMaxEncodedFrame];
        const size_t n = encode_frame(f, wire, sizeof wire);
        if (n == 0 || n > kMaxEncodedFrame) fail("delivered frame does not re-encode", f);
        FrameDecoder again;
        Frame g;
        FrameDecoder::Result last = FrameDecoder::Result::none;
        for (size_t k = 0; k < n; ++k) last = again.push(wire[k], g);
        if (last != FrameDecoder::Result::frame || !same(f, g)) fail("frame round trip", f);
        check_decoders(f);
    }
    const FrameDecoder::Stats& s = d.stats();
    const uint32_t counted_errors = s.crc_errors + s.cobs_errors + s.length_errors + s.overruns;
    if (s.frames != frames || counted_errors != errors) {
        Frame none{};
        fail("decoder statistics disagree with its results", none);
    }
}

void check_raw_frame(const uint8_t* data, size_t size) {
    if (size < 2) return;
    Frame f;
    f.type = data[0];
    f.seq = data[1];
    const size_t len = size - 2 > kMaxPayload ? kMaxPayload : size - 2;
    f.len = static_cast<uint8_t>(len);
    memcpy(f.payload, data + 2, len);
    check_decoders(f);
}

void check_cobs(const uint8_t* data, size_t size) {
    static uint8_t out[4096];
    static uint8_t enc[4096 + 4096 / 254 + 1];
    static uint8_t back[4096];
    if (size > sizeof out) return;
    const size_t n = cobs_decode(data, size, out, sizeof out);
    if (n == 0) return;
    const size_t m = cobs_encode(out, n, enc, sizeof enc);
    if (m == 0 || m > cobs_max_encoded(n)) abort();
    for (size_t i = 0; i < m; ++i) {
        if (enc[i] == 0) abort();
    }
    if (cobs_decode(enc, m, back, sizeof back) != n || memcmp(out, back, n) != 0) abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    check_stream(data, size);
    check_raw_frame(data, size);
    check_cobs(data, size);
    return 0;
}
