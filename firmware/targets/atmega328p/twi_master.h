// Interrupt-driven TWI (I2C) master at 400 kHz for the INA219 on A4/A5.
//
// transfer() starts the transaction, lets the TWI interrupt walk it through its states, and waits
// for the result for at most kTwiTimeoutUs: a missing sensor gives nack_address, a stuck bus or a
// slave that stretches the clock forever gives timeout (the TWI unit is then reset), never a hang.
// start_reads() hands the interrupt a list of register reads and returns at once: the handler
// chains them with repeated starts (no stop between them, so no wait for one) and the caller
// looks at reads_status() later; cancel_reads() resets the unit if they never finish.
// The interrupt path is used rather than polling TWINT, which is also what simavr models right.
#pragma once
#include <stddef.h>
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

constexpr uint32_t kTwiHz = 400000;
constexpr uint32_t kTwiTimeoutUs = 2000;

class TwiMaster {
public:
    void begin();
    // hal::I2c's call (bound at compile time: core/hal.h, bound_board.h). Times out on
    // servo_frame().micros().
    hal::I2cStatus transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len);
    bool start_reads(uint8_t addr7, const uint8_t* regs, uint8_t n, uint8_t each, uint8_t* rx);
    hal::I2cStatus reads_status();
    void cancel_reads();

    void on_twi();  // TWI handler body

private:
    void finish(hal::I2cStatus status);
    void wait_for_stop();
    // Sets up a transaction (and reads_left more register reads after it) and starts it.
    void launch(uint8_t addr7, const uint8_t* tx, uint8_t tx_len, uint8_t* rx, uint8_t rx_len, uint8_t reads_left);
    void reset_unit();

    const uint8_t* tx_ = nullptr;
    uint8_t* rx_ = nullptr;
    uint8_t addr_ = 0;
    uint8_t tx_len_ = 0, rx_len_ = 0;
    uint8_t reads_left_ = 0;  // start_reads(): reads after the current one (each one pointer byte on from tx_)
    volatile uint8_t tx_i_ = 0, rx_i_ = 0;
    volatile uint8_t busy_ = 0;
    uint8_t addr_phase_ = 0;  // the address byte is on the bus
    volatile hal::I2cStatus status_ = hal::I2cStatus::ok;
};

TwiMaster& twi_master();

}  // namespace avr
}  // namespace gl
