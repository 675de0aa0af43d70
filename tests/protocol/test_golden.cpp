// Golden bytes: every message and ACK body of samples::all_frames() as fixed byte strings, and
// fingerprints of what write()/read() do with a buffer too short at every length. A change here is a change of
// the wire format or of what a caller sees, never a refactoring detail.
#include <doctest/doctest.h>
#include <stdio.h>
#include <string.h>

#include <string>

#include "frame_helpers.h"
#include "sample_messages.h"

using namespace gl::proto;
using namespace gl::proto::testing;

namespace {

std::string hex(const uint8_t* p, size_t n) {
    std::string s;
    char b[3];
    for (size_t i = 0; i < n; ++i) {
        snprintf(b, sizeof b, "%02x", p[i]);
        s += b;
    }
    return s;
}

// type, seq and payload of one frame, e.g. "10 03 1603...".
std::string frame_hex(const Frame& f) {
    return hex(&f.type, 1) + " " + hex(&f.seq, 1) + " " + hex(f.payload, f.len);
}

struct Fnv {
    uint32_t h = 2166136261u;
    void add(const uint8_t* p, size_t n) {
        for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
    }
    void add(size_t v) {
        const uint8_t b[2] = {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8)};
        add(b, 2);
    }
};

// What write() leaves in a buffer of every capacity below the full size (ok, size, bytes), and
// what read() makes of every truncation of the full encoding and of one extra byte (result,
// ok, remaining, and the fields it stored into a target filled with 0xA5, re-encoded).
template <class T>
uint32_t truncation_fingerprint(const T& x) {
    Fnv h;
    uint8_t full[kMaxPayload + 1];
    Writer w0(full, kMaxPayload);
    write(w0, x);
    REQUIRE(w0.ok());
    const size_t n = w0.size();
    full[n] = 0x3C;
    for (size_t cap = 0; cap <= n; ++cap) {
        uint8_t buf[kMaxPayload];
        memset(buf, 0xEE, sizeof buf);
        Writer w(buf, cap);
        write(w, x);
        h.add(w.ok());
        h.add(w.size());
        h.add(buf, n);
    }
    for (size_t len = 0; len <= n + 1; ++len) {
        T y;
        memset(&y, 0xA5, sizeof y);
        Reader r(full, len);
        const bool ok = read(r, y);
        h.add(ok);
        h.add(r.ok());
        h.add(r.remaining());
        uint8_t back[kMaxPayload];
        memset(back, 0xEE, sizeof back);
        Writer wb(back, sizeof back);
        write(wb, y);
        h.add(wb.ok());
        h.add(wb.size());
        h.add(back, sizeof back);
    }
    return h.h;
}

}  // namespace

TEST_CASE("every sample message and ACK has the recorded payload bytes") {
    const char* const expect[] = {
        "01 01 ",
        "02 02 00ff007f80",
        "10 03 1603a81614051405d0072003e015b80bcc1050148813ac0d",
        "11 04 ",
        "12 05 05dc05ffde186cee58026009",
        "13 06 08",
        "14 07 0700ac0d6810901af401401fdc0506ffdc055802",
        "15 08 ",
        "16 09 ",
        "17 0a f4011400",
        "20 0b 002af9c0e012fdc0e0fa00c0e0e204c0e02efb",
        "21 0c 0700ff",
        "22 0d ",
        "23 0e ",
        "24 0f ",
        "25 10 ",
        "40 11 0100020107002a000402070030",
        "41 12 80ee360002c7cf9d13006cca88009435770600e8035704c6043505a40513068206f1066007",
        "42 13 9a15000040771b00405489000700012902",
        "43 14 040b7117",
        "71 15 100304",
        "70 16 010100020107002a000402070030",
        "70 17 02efbeadde010002",
        "70 18 111603a81614051405d0072003e015b80bcc1050148813ac0d",
        "70 19 1305dc05ffde186cee58026009",
        "70 1a 150700ac0d6810901af401401fdc0506ffdc055802",
        "70 1b 23020015cd5b07ffff0300",
        "70 1c 249a15000040771b00405489000700012902",
        "70 1d 10",
    };
    const auto frames = samples::all_frames();
    REQUIRE(frames.size() == sizeof expect / sizeof expect[0]);
    for (size_t i = 0; i < frames.size(); ++i) {
        CAPTURE(i);
        CHECK(frame_hex(frames[i]) == expect[i]);
    }
}

TEST_CASE("write() and read() stop at the same field on a short buffer as before") {
    CHECK(truncation_fingerprint(paper_active_gait_wire()) == 0xab7eb388u);
    CHECK(truncation_fingerprint(samples::servo_cal()) == 0x04fbc7bau);
    CHECK(truncation_fingerprint(ServoIndexWire{8}) == 0x69a32e81u);
    CHECK(truncation_fingerprint(samples::geometry()) == 0x8a9eafacu);
    CHECK(truncation_fingerprint(samples::link_config()) == 0x8a668a6au);
    CHECK(truncation_fingerprint(samples::hold_pose()) == 0x0c6ad383u);
    CHECK(truncation_fingerprint(samples::start_trial()) == 0xd0302c7eu);
    CHECK(truncation_fingerprint(samples::status()) == 0xdd70edbeu);
    CHECK(truncation_fingerprint(samples::ping()) == 0x8a55b48bu);
    CHECK(truncation_fingerprint(samples::ping_ack()) == 0xdf614a37u);
    CHECK(truncation_fingerprint(samples::hello()) == 0x3bd1808fu);
    CHECK(truncation_fingerprint(samples::telemetry()) == 0xc692e651u);
    CHECK(truncation_fingerprint(samples::trial_done()) == 0x06024aa8u);
    CHECK(truncation_fingerprint(samples::event()) == 0x0fe1d13fu);
    CHECK(truncation_fingerprint(samples::nack()) == 0xb23d6c94u);
}

TEST_CASE("a read stopped by the end keeps the elements of an array that fit") {
    // 7 bytes of SET_GAIT: period, phase[0], phase[1] and half of phase[2].
    const uint8_t b[7] = {0x16, 0x03, 0xa8, 0x16, 0x14, 0x05, 0x14};
    GaitWire g;
    memset(&g, 0xA5, sizeof g);
    Reader r(b, sizeof b);
    CHECK_FALSE(read(r, g));
    CHECK(g.period_ms == 790);
    CHECK(g.phase[0] == 5800);
    CHECK(g.phase[1] == 1300);
    CHECK(g.phase[2] == 0xA5A5);
    CHECK(r.remaining() == 1);
}

TEST_CASE("a write stopped by the end keeps the elements of an array that fit") {
    uint8_t b[8];
    memset(b, 0xEE, sizeof b);
    Writer w(b, 6);  // mode and two of the nine values, then half a value: refused
    write(w, samples::hold_pose());
    CHECK_FALSE(w.ok());
    CHECK(w.size() == 5);
    CHECK(hex(b, sizeof b) == "002af9c0e0eeeeee");
}
