#include "protocol/crc16.h"

namespace gl {
namespace proto {

// Byte at a time without a table (a 512-byte table would cost a quarter of the ATmega328P's
// RAM, or flash reads through pgm_read): for the polynomial x^16 + x^12 + x^5 + 1 the eight
// bit steps of one byte fold into three shifts of x = (crc >> 8) ^ byte, x ^= x >> 4
// (~4x fewer cycles than the bitwise loop on the AVR; the telemetry frame is CRC'd every time).
// The new crc (crc << 8) ^ (x << 12) ^ (x << 5) ^ x is put together a byte at a time: high byte
// crc_lo ^ (x << 4) ^ (x >> 3), low byte (x << 5) ^ x, all 8-bit shifts (a 16-bit x << 5 is a
// five-step loop on the AVR). Equal for every crc and byte (checked over all 2^24 pairs).
uint16_t crc16_ccitt(const uint8_t* data, size_t n, uint16_t crc) {
    uint8_t hi = static_cast<uint8_t>(crc >> 8);
    uint8_t lo = static_cast<uint8_t>(crc);
    for (size_t i = 0; i < n; ++i) {
        uint8_t x = static_cast<uint8_t>(hi ^ data[i]);
        x = static_cast<uint8_t>(x ^ (x >> 4));
        hi = static_cast<uint8_t>(lo ^ static_cast<uint8_t>(x << 4) ^ (x >> 3));
        lo = static_cast<uint8_t>(static_cast<uint8_t>(x << 5) ^ x);
    }
    return static_cast<uint16_t>(hi << 8 | lo);
}

}  // namespace proto
}  // namespace gl
