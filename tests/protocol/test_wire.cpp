#include <doctest/doctest.h>

#include "protocol/wire.h"

using namespace gl::proto;

TEST_CASE("Writer writes little-endian two's complement fields") {
    uint8_t buf[16] = {};
    Writer w(buf, sizeof buf);
    w.u8(0xAB);
    w.i8(-2);
    w.u16(0x1234);
    w.i16(-300);
    w.u32(0xDEADBEEFu);
    w.i32(-100000);
    REQUIRE(w.ok());
    CHECK(w.size() == 14);
    const uint8_t expect[14] = {0xAB, 0xFE, 0x34, 0x12, 0xD4, 0xFE, 0xEF, 0xBE, 0xAD, 0xDE, 0x60, 0x79, 0xFE, 0xFF};
    for (size_t i = 0; i < 14; ++i) CHECK(buf[i] == expect[i]);
}

TEST_CASE("Writer stops at the end of its buffer and stays failed") {
    uint8_t buf[5] = {0, 0, 0, 0, 0x77};
    Writer w(buf, 4);
    w.u16(0x0102);
    w.u32(0x03040506);  // does not fit: nothing written
    CHECK_FALSE(w.ok());
    CHECK(w.size() == 2);
    w.u8(0x09);  // even a fitting write is refused once failed
    CHECK(w.size() == 2);
    CHECK(buf[2] == 0);
    CHECK(buf[4] == 0x77);  // never wrote past the capacity
}

TEST_CASE("Reader reads what Writer wrote and detects the end") {
    uint8_t buf[14];
    Writer w(buf, sizeof buf);
    w.u8(200);
    w.i8(-128);
    w.u16(65535);
    w.i16(-32768);
    w.u32(4000000000u);
    w.i32(-2147483647 - 1);
    REQUIRE(w.ok());
    Reader r(buf, w.size());
    uint8_t a;
    int8_t b;
    uint16_t c;
    int16_t d;
    uint32_t e;
    int32_t f;
    CHECK(r.u8(a));
    CHECK(r.i8(b));
    CHECK(r.u16(c));
    CHECK(r.i16(d));
    CHECK(r.u32(e));
    CHECK_FALSE(r.at_end());
    CHECK(r.i32(f));
    CHECK(r.at_end());
    CHECK(r.ok());
    CHECK(a == 200);
    CHECK(b == -128);
    CHECK(c == 65535);
    CHECK(d == -32768);
    CHECK(e == 4000000000u);
    CHECK(f == -2147483647 - 1);
    uint8_t extra = 0x5A;
    CHECK_FALSE(r.u8(extra));
    CHECK(extra == 0x5A);  // a failed read leaves the target alone
    CHECK_FALSE(r.ok());
}

TEST_CASE("Reader refuses a field that straddles the end") {
    const uint8_t buf[3] = {1, 2, 3};
    Reader r(buf, 3);
    uint16_t v = 0;
    CHECK(r.u16(v));
    CHECK(v == 0x0201);
    uint16_t w = 0xBEEF;
    CHECK_FALSE(r.u16(w));
    CHECK(w == 0xBEEF);
    CHECK_FALSE(r.ok());
}
