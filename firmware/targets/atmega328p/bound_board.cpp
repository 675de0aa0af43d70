// The bound board's calls (bound_board.h): each goes to this board's one driver. LTO inlines
// them into the core's call sites.
#include "hal.h"  // with GAITLAB_BOUND_BOARD: bound_board.h

#include "eeprom_storage.h"
#include "servo_frame.h"
#include "system.h"
#include "twi_master.h"
#include "usart.h"

namespace gl {
namespace hal {

// Never read (the functions are static); defined for the odr all the same.
constexpr BoundClock Board::clock;
constexpr BoundUart Board::uart;
constexpr BoundI2c Board::i2c;
constexpr BoundServos Board::servos;
constexpr BoundStorage Board::storage;
constexpr BoundSystem Board::system;

uint32_t BoundClock::micros() { return avr::servo_frame().micros(); }

size_t BoundUart::read(uint8_t* buf, size_t max) { return avr::usart0().read(buf, max); }
size_t BoundUart::write(const uint8_t* buf, size_t n) { return avr::usart0().write(buf, n); }
size_t BoundUart::write_space() { return avr::usart0().write_space(); }
uint16_t BoundUart::take_rx_lost() { return avr::usart0().take_rx_lost(); }

I2cStatus BoundI2c::transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) {
    return avr::twi_master().transfer(addr7, tx, tx_len, rx, rx_len);
}
bool BoundI2c::start_reads(uint8_t addr7, const uint8_t* regs, uint8_t n, uint8_t each, uint8_t* rx) {
    return avr::twi_master().start_reads(addr7, regs, n, each, rx);
}
I2cStatus BoundI2c::reads_status() { return avr::twi_master().reads_status(); }
void BoundI2c::cancel_reads() { avr::twi_master().cancel_reads(); }

void BoundServos::set_pulse_us(uint8_t channel, uint16_t width_us) {
    avr::servo_frame().set_pulse_us(channel, width_us);
}

uint16_t BoundStorage::size() { return avr::EepromStorage::size(); }
bool BoundStorage::read(uint16_t addr, uint8_t* buf, uint16_t n) { return avr::EepromStorage::read(addr, buf, n); }
bool BoundStorage::write(uint16_t addr, const uint8_t* buf, uint16_t n) {
    return avr::EepromStorage::write(addr, buf, n);
}

ResetCause BoundSystem::reset_cause() { return avr::AvrSystem::reset_cause(); }
void BoundSystem::watchdog_kick() { avr::AvrSystem::watchdog_kick(); }

}  // namespace hal
}  // namespace gl
