#include "protocol/crc16.h"

namespace gl {
namespace proto {

// Byte at a time without a table (a 512-byte table would cost a quarter of the ATmega328P's
// RAM, or flash reads through pgm_read): for the polynomial x^16 + x^12 + x^5 + 1 the eight
// bit steps of one byte fold into three shifts of x = (crc >> 8) ^ byte, x ^= x >> 4
// (~4x fewer cycles than the bitwise loop on the AVR; the telemetry frame is CRC'd every time).
uint16_t crc16_ccitt(const uint8_t* data, size_t n, uint16_t crc) {
    for (size_t i = 0; i < n; ++i) {
        uint8_t x = static_cast<uint8_t>((crc >> 8) ^ data[i]);
        x = static_cast<uint8_t>(x ^ (x >> 4));
        crc = static_cast<uint16_t>((crc << 8) ^ (static_cast<uint16_t>(x) << 12) ^ (static_cast<uint16_t>(x) << 5) ^ x);
    }
    return crc;
}

}  // namespace proto
}  // namespace gl
