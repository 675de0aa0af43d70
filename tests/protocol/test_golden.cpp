// Golden bytes: every message and ACK body of samples::all_frames(), byte for byte, and the
// record pieces of the EEPROM calibration. A change here is a change of the wire format
// (docs/protocol.md, section 5), never a refactoring detail.
#include <doctest/doctest.h>
#include <stdio.h>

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
std::string frame_hex(const Frame& f) { return hex(&f.type, 1) + " " + hex(&f.seq, 1) + " " + hex(f.payload, f.len); }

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
        "26 1e 64d8",
        "27 1f ",
    };
    const auto frames = samples::all_frames();
    REQUIRE(frames.size() == sizeof expect / sizeof expect[0]);
    for (size_t i = 0; i < frames.size(); ++i) {
        CAPTURE(i);
        CHECK(frame_hex(frames[i]) == expect[i]);
    }
}

TEST_CASE("the EEPROM record's pieces are the wire bytes of SET_GEOMETRY and SET_SERVO_CAL") {
    uint8_t g[kGeometryWireSize + 1];
    g[kGeometryWireSize] = 0x3C;
    to_wire(samples::geometry(), g);
    CHECK(hex(g, sizeof g) ==
          "0700ac0d6810901af401401fdc0506ffdc055802"
          "3c");  // nothing past its end
    GeometryWire y{};
    from_wire(g, y);
    CHECK(uint16_t(y.robot_id) == 7);
    CHECK(int16_t(y.x_offset_cmm) == -250);
    CHECK(uint16_t(y.max_slew_deg_s) == 600);

    uint8_t s[kServoCalWireSize + 1];
    s[kServoCalWireSize] = 0x3C;
    to_wire(samples::servo_cal(), s);
    CHECK(hex(s, sizeof s) ==
          "05dc05ffde186cee58026009"
          "3c");
    ServoCalWire c{};
    from_wire(s, c);
    CHECK(c.index == 5);
    CHECK(c.direction == -1);
    CHECK(int16_t(c.zero_cdeg) == -4500);
    CHECK(uint16_t(c.max_us) == 2400);
}
