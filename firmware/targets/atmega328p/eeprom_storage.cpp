#include "eeprom_storage.h"
#include <avr/eeprom.h>
#include <avr/io.h>

namespace gl {
namespace avr {

uint16_t EepromStorage::size() { return (uint16_t)(E2END + 1); }

bool EepromStorage::read(uint16_t addr, uint8_t* buf, uint16_t n) {
    if (addr > size() || n > size() - addr) return false;
    eeprom_read_block(buf, (const void*)(uintptr_t)addr, n);
    return true;
}

bool EepromStorage::write(uint16_t addr, const uint8_t* buf, uint16_t n) {
    if (addr > size() || n > size() - addr) return false;
    eeprom_update_block(buf, (void*)(uintptr_t)addr, n);
    return true;
}

}  // namespace avr
}  // namespace gl
