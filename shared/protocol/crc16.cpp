#include "protocol/crc16.h"

namespace gl {
namespace proto {

// Bitwise rather than table-driven: a 512-byte table would cost a quarter of the ATmega328P's
// RAM (or flash reads through pgm_read), and frames are at most 98 bytes at 115200 baud.
uint16_t crc16_ccitt(const uint8_t* data, size_t n, uint16_t crc) {
    for (size_t i = 0; i < n; ++i) {
        crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
        for (uint8_t bit = 0; bit < 8; ++bit) {
            if (crc & 0x8000u) {
                crc = static_cast<uint16_t>((crc << 1) ^ 0x1021u);
            } else {
                crc = static_cast<uint16_t>(crc << 1);
            }
        }
    }
    return crc;
}

}  // namespace proto
}  // namespace gl
