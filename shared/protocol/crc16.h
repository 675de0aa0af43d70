// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, MSB first (no reflection), no
// final xor. Check value: "123456789" -> 0x29B1. Detects every single-bit and every odd-bit
// error and every burst up to 16 bits.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace gl {
namespace proto {

// Pass the previous result as crc to continue a CRC over several pieces.
uint16_t crc16_ccitt(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF);

}  // namespace proto
}  // namespace gl
