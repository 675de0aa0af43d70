// hal::Storage on the ATmega328P's 1024-byte EEPROM. Writes use eeprom_update_block (only
// changed bytes are written: ~3.4 ms each, and the cells last ~100k writes).
#pragma once
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

// hal::Storage's calls, bound at compile time (core/hal.h, bound_board.h): static, the chip has
// one EEPROM and the object no state.
class EepromStorage {
public:
    static uint16_t size();
    static bool read(uint16_t addr, uint8_t* buf, uint16_t n);
    static bool write(uint16_t addr, const uint8_t* buf, uint16_t n);
};

}  // namespace avr
}  // namespace gl
