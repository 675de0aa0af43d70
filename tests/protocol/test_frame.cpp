#include <doctest/doctest.h>

#include <random>

#include "frame_helpers.h"
#include "protocol/crc16.h"
#include "sample_messages.h"

using namespace gl::proto;
using namespace gl::proto::testing;

namespace {

// Frames whose corruption is tried bit by bit: every message type plus the extremes.
std::vector<Frame> test_frames() {
    std::vector<Frame> v = samples::all_frames();
    v.push_back(make_frame(0x00, 0x00, {}));                        // all-zero header, empty payload
    v.push_back(make_frame(0xFF, 0xFF, Bytes(kMaxPayload, 0xFF)));  // longest, no zero at all
    v.push_back(make_frame(0x41, 0x00, Bytes(kMaxPayload, 0x00)));  // longest, all zeros
    Bytes mixed(kMaxPayload);
    for (size_t i = 0; i < mixed.size(); ++i) mixed[i] = static_cast<uint8_t>(i % 7 == 0 ? 0 : i);
    v.push_back(make_frame(0x10, 0x80, mixed));
    return v;
}

}  // namespace

TEST_CASE("kMaxEncodedFrame is the COBS worst case of 2 + 48 + 2 bytes plus the delimiter") {
    static_assert(kMaxRawFrame == 52, "type + seq + 48 + crc");
    static_assert(kMaxEncodedFrame == 54, "52 + one COBS code + delimiter");
    Frame f = make_frame(0xFF, 0xFF, Bytes(kMaxPayload, 0xFF));
    CHECK(wire(f).size() <= kMaxEncodedFrame);
}

TEST_CASE("encode_frame lays out type, seq, payload and a little-endian CRC, then COBS and 0x00") {
    const Frame f = make_frame(0x21, 0x05, {0x07, 0x00, 0x01});
    const uint8_t raw[] = {0x21, 0x05, 0x07, 0x00, 0x01};
    const uint16_t crc = crc16_ccitt(raw, sizeof raw);
    const Bytes expect = {
        0x04, 0x21, 0x05, 0x07, 0x04, 0x01, static_cast<uint8_t>(crc & 0xFF), static_cast<uint8_t>(crc >> 8), 0x00};
    // Only valid as written when neither CRC byte is zero, which holds for this frame.
    REQUIRE((crc & 0xFF) != 0);
    REQUIRE((crc >> 8) != 0);
    CHECK(wire(f) == expect);
}

TEST_CASE("encode_frame refuses an oversized payload and a too small buffer") {
    Frame f = make_frame(0x10, 1, Bytes(kMaxPayload, 0x33));
    uint8_t out[kMaxEncodedFrame];
    f.len = kMaxPayload + 1;
    CHECK(encode_frame(f, out, sizeof out) == 0);
    f.len = kMaxPayload;
    const size_t n = encode_frame(f, out, sizeof out);
    REQUIRE(n > 0);
    for (size_t cap = 0; cap < n; ++cap) CHECK(encode_frame(f, out, cap) == 0);
    CHECK(encode_frame(f, out, n) == n);
}

TEST_CASE("every test frame survives encode -> stream decode unchanged") {
    FrameDecoder d;
    Bytes stream;
    const auto frames = test_frames();
    for (const Frame& f : frames) {
        Bytes w = wire(f);
        stream.insert(stream.end(), w.begin(), w.end());
    }
    const auto got = feed(d, stream);
    REQUIRE(got.size() == frames.size());
    for (size_t i = 0; i < got.size(); ++i) CHECK(same_frame(got[i], frames[i]));
    CHECK(d.stats().frames == frames.size());
    CHECK(d.stats().crc_errors == 0);
    CHECK(d.stats().cobs_errors == 0);
    CHECK(d.stats().length_errors == 0);
    CHECK(d.stats().overruns == 0);
}

TEST_CASE("every single-bit flip of an encoded frame is rejected") {
    const Frame after = make_frame(0x23, 0x99, {});  // a good frame sent after the damaged one
    const Bytes after_wire = wire(after);
    size_t flips = 0;
    for (const Frame& f : test_frames()) {
        const Bytes good = wire(f);
        for (size_t i = 0; i < good.size(); ++i) {
            for (int bit = 0; bit < 8; ++bit) {
                Bytes bad = good;
                bad[i] ^= static_cast<uint8_t>(1u << bit);
                // A flipped delimiter would merge this frame with the next; the flush byte a
                // sender puts before each frame ends it.
                bad.push_back(0x00);
                bad.insert(bad.end(), after_wire.begin(), after_wire.end());
                FrameDecoder d;
                const auto got = feed(d, bad);
                CAPTURE(f.type);
                CAPTURE(i);
                CAPTURE(bit);
                REQUIRE(got.size() == 1);          // nothing from the damaged frame...
                CHECK(same_frame(got[0], after));  // ...and the next one is intact
                const auto& st = d.stats();
                CHECK(st.crc_errors + st.cobs_errors + st.length_errors + st.overruns >= 1);
                ++flips;
            }
        }
    }
    MESSAGE("single-bit flips tried: " << flips);
    CHECK(flips > 4000);  // every bit of every sample frame (4920 with kMaxPayload 48)
}

TEST_CASE("truncated frames are rejected and the decoder goes on") {
    const Frame next = make_frame(0x22, 0x42, {});
    const Bytes next_wire = wire(next);
    for (const Frame& f : test_frames()) {
        const Bytes good = wire(f);
        // Every strict prefix of the encoded bytes (without the delimiter), then a delimiter.
        for (size_t n = 1; n + 1 < good.size(); ++n) {
            Bytes cut(good.begin(), good.begin() + static_cast<long>(n));
            cut.push_back(0x00);
            cut.insert(cut.end(), next_wire.begin(), next_wire.end());
            FrameDecoder d;
            const auto got = feed(d, cut);
            CAPTURE(f.type);
            CAPTURE(n);
            REQUIRE(got.size() == 1);
            CHECK(same_frame(got[0], next));
        }
    }
}

TEST_CASE("specific errors are counted under their own heading") {
    FrameDecoder d;
    Frame out{};
    // COBS: block code promises 4 bytes, 1 arrives.
    for (uint8_t b : Bytes{0x05, 0x11, 0x00}) d.push(b, out);
    CHECK(d.stats().cobs_errors == 1);
    // Length: decodes to 3 bytes, shorter than type + seq + crc.
    for (uint8_t b : Bytes{0x04, 0x11, 0x22, 0x33, 0x00}) d.push(b, out);
    CHECK(d.stats().length_errors == 1);
    // CRC: a 4-byte frame with a wrong CRC.
    for (uint8_t b : Bytes{0x05, 0x01, 0x02, 0x03, 0x04, 0x00}) d.push(b, out);
    CHECK(d.stats().crc_errors == 1);
    CHECK(d.stats().frames == 0);
    // Empty frames are silent.
    for (int i = 0; i < 10; ++i) CHECK(d.push(0x00, out) == FrameDecoder::Result::none);
    CHECK(d.stats().crc_errors + d.stats().cobs_errors + d.stats().length_errors + d.stats().overruns == 3);
    d.reset();
    CHECK(d.stats().cobs_errors == 0);
    CHECK(d.stats().length_errors == 0);
    CHECK(d.stats().crc_errors == 0);
}

TEST_CASE("push reports error on the delimiter of a bad frame and frame on a good one") {
    FrameDecoder d;
    Frame out{};
    CHECK(d.push(0x03, out) == FrameDecoder::Result::none);
    CHECK(d.push(0x11, out) == FrameDecoder::Result::none);
    CHECK(d.push(0x00, out) == FrameDecoder::Result::error);
    const Bytes w = wire(make_frame(0x02, 0x07, {0xAB}));
    for (size_t i = 0; i + 1 < w.size(); ++i) CHECK(d.push(w[i], out) == FrameDecoder::Result::none);
    CHECK(d.push(0x00, out) == FrameDecoder::Result::frame);
    CHECK(out.type == 0x02);
    CHECK(out.seq == 0x07);
    CHECK(out.len == 1);
    CHECK(out.payload[0] == 0xAB);
}

TEST_CASE("overlong frames are counted as overruns and the decoder recovers") {
    const Frame good = samples::all_frames()[2];  // SET_GAIT
    const Bytes good_wire = wire(good);

    SUBCASE("a long run of line noise without delimiter") {
        FrameDecoder d;
        Bytes noise(1000);
        std::mt19937 rng(7);
        for (auto& b : noise) b = static_cast<uint8_t>(1 + rng() % 255);
        noise.push_back(0x00);
        noise.insert(noise.end(), good_wire.begin(), good_wire.end());
        const auto got = feed(d, noise);
        CHECK(d.stats().overruns == 1);
        REQUIRE(got.size() == 1);
        CHECK(same_frame(got[0], good));
    }
    SUBCASE("a well-formed frame one byte too long (raw 101 bytes, valid CRC)") {
        Bytes raw(kMaxRawFrame + 1 - kFrameCrcSize, 0x5A);
        const uint16_t crc = crc16_ccitt(raw.data(), raw.size());
        raw.push_back(static_cast<uint8_t>(crc & 0xFF));
        raw.push_back(static_cast<uint8_t>(crc >> 8));
        Bytes enc(cobs_max_encoded(raw.size()) + 1);
        const size_t n = cobs_encode(raw.data(), raw.size(), enc.data(), enc.size());
        REQUIRE(n > 0);
        enc.resize(n);
        enc.push_back(0x00);
        enc.insert(enc.end(), good_wire.begin(), good_wire.end());
        FrameDecoder d;
        const auto got = feed(d, enc);
        CHECK(d.stats().overruns == 1);
        REQUIRE(got.size() == 1);
        CHECK(same_frame(got[0], good));
    }
    SUBCASE("a frame of exactly the maximum length is not an overrun") {
        FrameDecoder d;
        const Frame longest = make_frame(0x41, 0x01, Bytes(kMaxPayload, 0x00));
        const auto got = feed(d, wire(longest));
        CHECK(d.stats().overruns == 0);
        REQUIRE(got.size() == 1);
        CHECK(same_frame(got[0], longest));
    }
}

TEST_CASE("random garbage between and inside frames costs at most the garbled frame") {
    std::mt19937 rng(20240611);
    const auto frames = samples::all_frames();
    size_t spurious = 0;
    size_t delivered_good = 0;
    size_t expected_good = 0;
    FrameDecoder d;
    for (int round = 0; round < 2000; ++round) {
        const Frame& f = frames[rng() % frames.size()];
        Bytes w = wire(f);
        Bytes stream;
        // Garbage between frames, zeros included, then the flush byte senders put first.
        const size_t g = rng() % 40;
        for (size_t k = 0; k < g; ++k) stream.push_back(static_cast<uint8_t>(rng() % 256));
        stream.push_back(0x00);
        bool garbled = false;
        if (rng() % 3 == 0) {
            // Garbage inside the frame: overwrite or insert bytes before the delimiter.
            const size_t k = rng() % (w.size() - 1);
            const uint8_t junk = static_cast<uint8_t>(rng() % 256);
            if (rng() % 2) {
                if (w[k] != junk) {
                    w[k] = junk;
                    garbled = true;
                }
            } else {
                w.insert(w.begin() + static_cast<long>(k), junk);
                garbled = true;
            }
        }
        stream.insert(stream.end(), w.begin(), w.end());
        if (!garbled) ++expected_good;
        for (const Frame& got : feed(d, stream)) {
            if (!garbled && same_frame(got, f)) {
                ++delivered_good;
            } else {
                ++spurious;  // a random chunk that happened to pass the CRC (odds 1 in 65536)
            }
        }
    }
    MESSAGE("good frames " << delivered_good << "/" << expected_good << ", spurious " << spurious << ", crc errors "
                           << d.stats().crc_errors << ", cobs errors " << d.stats().cobs_errors << ", length errors "
                           << d.stats().length_errors);
    CHECK(expected_good > 1000);
    CHECK(delivered_good == expected_good);  // every undamaged frame after garbage arrives
    CHECK(spurious == 0);
}

TEST_CASE("discard_partial drops a half-received frame but keeps statistics") {
    FrameDecoder d;
    Frame out{};
    for (uint8_t b : Bytes{0x03, 0x11, 0x00}) d.push(b, out);
    REQUIRE(d.stats().cobs_errors == 1);
    const Bytes w = wire(make_frame(0x22, 3, {}));
    for (size_t i = 0; i < 3; ++i) d.push(w[i], out);
    d.discard_partial();
    const auto got = feed(d, w);
    REQUIRE(got.size() == 1);
    CHECK(got[0].type == 0x22);
    CHECK(d.stats().cobs_errors == 1);
}

TEST_CASE("the worked examples of docs/protocol.md are what the code sends") {
    Frame f{};
    REQUIRE(encode(StartTrialWire{7, 1}, f, 0x05));
    CHECK(wire(f) == Bytes{0x04, 0x21, 0x05, 0x07, 0x04, 0x01, 0x1D, 0x9A, 0x00});
    REQUIRE(encode_ack(kStartTrial, nullptr, 0, f, 0x05));
    CHECK(wire(f) == Bytes{0x06, 0x70, 0x05, 0x21, 0x22, 0xDF, 0x00});
    REQUIRE(encode_nack(kSetGait, NackCode::bad_parameter, param_duty(1), f, 0x06));
    CHECK(wire(f) == Bytes{0x08, 0x71, 0x06, 0x10, 0x03, 0x04, 0xF6, 0xD7, 0x00});
}
