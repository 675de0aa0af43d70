#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "flash/intel_hex.h"

using gl::flash::HexError;
using gl::flash::parse_intel_hex;

namespace {

std::string error_of(const std::string& text) {
    std::istringstream in(text);
    try {
        parse_intel_hex(in, "fw.hex");
    } catch (const HexError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("the HEX reader takes objcopy's records and places them by the extended addresses") {
    std::istringstream in(
        ":100000000C9434000C9446000C9446000C9446006A\n"
        ":0400100001020304E2\r\n"
        ":020000021000EC\n"  // segment base 0x10000
        ":02000000AABB99\n"
        ":0400000300007E007B\n"  // start address: ignored
        ":00000001FF\n");
    const auto img = parse_intel_hex(in, "fw.hex");
    REQUIRE(img.chunks.size() == 3);
    CHECK(img.data_bytes() == 16 + 4 + 2);
    CHECK(img.chunks[1].address == 0x10);
    CHECK(img.chunks[2].address == 0x10000);
    CHECK(img.end() == 0x10002);
    std::istringstream small(":0400100001020304E2\n:00000001FF\n");
    const auto flat = parse_intel_hex(small, "x").flat(0x20);
    CHECK(flat.size() == 0x20);
    CHECK(flat[0x0F] == 0xFF);
    CHECK(flat[0x10] == 0x01);
    CHECK(flat[0x13] == 0x04);
}

TEST_CASE("a HEX record with a missing or short payload is refused with its line, not read past its end") {
    // :00000002FE is an extended segment address record with none of its 2 data bytes.
    CHECK(error_of(":100000000C9434000C9446000C9446000C9446006A\n:00000002FE\n:00000001FF\n") ==
          "fw.hex:2: an extended segment address record carries 2 data bytes, this one 0");
    CHECK(error_of(":00000004FC\n:00000001FF\n") ==
          "fw.hex:1: an extended linear address record carries 2 data bytes, this one 0");
    CHECK(error_of(":0100000500FA\n:00000001FF\n") ==
          "fw.hex:1: a start linear address record carries 4 data bytes, this one 1");
    CHECK(error_of(":0100000100FE\n") == "fw.hex:1: an end-of-file record carries 0 data bytes, this one 1");
}

TEST_CASE("each malformed HEX record gets an error naming the line and what is wrong") {
    CHECK(error_of("100000000C9434000C9446000C9446000C9446006A\n") ==
          "fw.hex:1: does not start with ':' (not an Intel HEX record)");
    CHECK(error_of(":10000000XC9434000C9446000C9446000C9446006A\n") == "fw.hex:1: 'X' at column 10 is not a hex digit");
    CHECK(error_of(":100000000C9434000C9446000C9446000C9446006\n") == "fw.hex:1: odd number of hex digits (41)");
    CHECK(error_of(":0000\n") ==
          "fw.hex:1: record of 2 bytes is too short (length, address, type and checksum take 5)");
    CHECK(error_of(":100000000C9434000C9446000C94460061\n") ==
          "fw.hex:1: length field says 16 data bytes, the record has 12");
    CHECK(error_of(":100000000C9434000C9446000C9446000C9446006A\n:10001000FFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFF00\n") ==
          "fw.hex:2: checksum mismatch (the record says 0x00, its bytes need 0xF0)");
    CHECK(error_of(":00000006FA\n") == "fw.hex:1: unknown record type 0x06");
    CHECK(error_of(":00000001FF\n:0400100001020304E2\n") == "fw.hex:2: data after the end-of-file record");
    CHECK(error_of(":0400100001020304E2\n") == "fw.hex: no end-of-file record after line 1 (truncated file?)");
    CHECK(error_of(":0400100001020304E2\n:0400120001020304E0\n:00000001FF\n") ==
          "fw.hex:2: data at 0x0012-0x0015 overlaps line 1's");
}

TEST_CASE("an image past the flash it must fit in is refused by flat()") {
    std::istringstream in(":0400100001020304E2\n:00000001FF\n");
    const auto img = parse_intel_hex(in, "x");
    CHECK_THROWS_WITH_AS(img.flat(0x12), "image reaches byte 20, past the 18 bytes it must fit in", HexError);
}

TEST_CASE("a missing HEX file is named") {
    CHECK_THROWS_WITH_AS(gl::flash::read_intel_hex("/nonexistent/fw.hex"), "cannot read HEX file /nonexistent/fw.hex",
                         HexError);
}
