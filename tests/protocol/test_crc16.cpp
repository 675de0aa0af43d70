#include <doctest/doctest.h>

#include <string.h>

#include "protocol/crc16.h"

using namespace gl::proto;

TEST_CASE("CRC-16/CCITT-FALSE check value") {
    const char* s = "123456789";
    CHECK(crc16_ccitt(reinterpret_cast<const uint8_t*>(s), strlen(s)) == 0x29B1);
}

TEST_CASE("CRC-16/CCITT-FALSE of nothing is the initial value, single bytes match a reference") {
    CHECK(crc16_ccitt(nullptr, 0) == 0xFFFF);
    const uint8_t zero = 0x00;
    const uint8_t a = 'A';
    // Computed independently with a separate bit-by-bit reference (Python) of the same CRC.
    CHECK(crc16_ccitt(&zero, 1) == 0xE1F0);
    CHECK(crc16_ccitt(&a, 1) == 0xB915);
}

TEST_CASE("CRC-16 can be continued over pieces") {
    const uint8_t data[] = {0x21, 0x05, 0x07, 0x00, 0x01, 0xFF, 0x00, 0x80};
    const uint16_t whole = crc16_ccitt(data, sizeof data);
    for (size_t cut = 0; cut <= sizeof data; ++cut) {
        CHECK(crc16_ccitt(data + cut, sizeof data - cut, crc16_ccitt(data, cut)) == whole);
    }
}

TEST_CASE("CRC-16 changes on every single-bit flip of a message") {
    uint8_t data[24];
    for (size_t i = 0; i < sizeof data; ++i) data[i] = static_cast<uint8_t>(i * 37 + 11);
    const uint16_t good = crc16_ccitt(data, sizeof data);
    for (size_t i = 0; i < sizeof data; ++i) {
        for (int bit = 0; bit < 8; ++bit) {
            data[i] ^= static_cast<uint8_t>(1u << bit);
            CHECK(crc16_ccitt(data, sizeof data) != good);
            data[i] ^= static_cast<uint8_t>(1u << bit);
        }
    }
}
