// hal::Storage on the ATmega328P's 1024-byte EEPROM. Writes use eeprom_update_block (only
// changed bytes are written: ~3.4 ms each, and the cells last ~100k writes).
#pragma once
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

class EepromStorage final : public hal::Storage {
public:
    uint16_t size() const override;
    bool read(uint16_t addr, uint8_t* buf, uint16_t n) override;
    bool write(uint16_t addr, const uint8_t* buf, uint16_t n) override;
};

}  // namespace avr
}  // namespace gl
