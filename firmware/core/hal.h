// Hardware abstraction for the firmware core.
//
// The core never touches a register: every target (ATmega328P, the host emulator, the unit
// tests) provides these small interfaces, in the style of ArduPilot's AP_HAL: the host ones as
// implementations chosen at run time, the ATmega328P bound at compile time (hal::Board at the
// end of this file). All calls are non-blocking or bounded in time, so a missing peripheral can
// never hang the control loop.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace gl {
namespace hal {

// Monotonic time since boot. Wraps after ~71 minutes; callers compare with unsigned subtraction.
class Clock {
public:
    virtual uint32_t micros() const = 0;
protected:
    ~Clock() = default;
};

// Byte stream to the host (USART on the board, a pseudo-terminal in the emulator).
class Uart {
public:
    // Copies up to max received bytes into buf; returns how many (0 when none are waiting).
    virtual size_t read(uint8_t* buf, size_t max) = 0;
    // Queues up to n bytes for sending; returns how many were accepted (the rest are dropped by
    // the caller's choice, never blocked on).
    virtual size_t write(const uint8_t* buf, size_t n) = 0;
    // Free space in the transmit queue, so a sender can keep whole frames together.
    virtual size_t write_space() const = 0;
    // Received bytes lost since the last call: they arrived while the receive ring was full (or
    // the receiver itself overran, a chip's data overrun flag), saturating at 65535. The count
    // starts again from 0.
    virtual uint16_t take_rx_lost() = 0;
protected:
    ~Uart() = default;
};

// busy: background reads (I2c::start_reads) are still on the bus.
enum class I2cStatus : uint8_t { ok = 0, nack_address = 1, nack_data = 2, timeout = 3, bus_error = 4, busy = 5 };

// I2C master.
class I2c {
public:
    // One combined transaction, waited for: write tx_len bytes, then (if rx_len > 0) a repeated
    // start and read rx_len bytes. Returns within a bounded time (the target enforces a timeout).
    virtual I2cStatus transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) = 0;
    // Register reads in the background, so the control tick does not spend the bus time
    // waiting (two INA219 registers take ~0.3 ms at 400 kHz, 4,000 cycles of a 16 MHz tick):
    // for each i < n, one transaction that writes the register pointer regs[i] and reads `each`
    // bytes into rx + i * each. regs and rx must stay untouched until reads_status() stops
    // answering busy; it then gives ok or the first failure (the reads after it are not made).
    // False (nothing started) while earlier reads are still running. A target whose bus does
    // not run in the background (the emulator, the tests) makes the reads here, via transfer().
    virtual bool start_reads(uint8_t addr7, const uint8_t* regs, uint8_t n, uint8_t each, uint8_t* rx);
    virtual I2cStatus reads_status() { return reads_status_; }
    // Gives up reads still running (a stuck bus): reads_status() is then timeout.
    virtual void cancel_reads() {}
protected:
    ~I2c() = default;
    I2cStatus reads_status_ = I2cStatus::ok;
};

inline bool I2c::start_reads(uint8_t addr7, const uint8_t* regs, uint8_t n, uint8_t each, uint8_t* rx) {
    reads_status_ = I2cStatus::ok;
    for (uint8_t i = 0; i < n && reads_status_ == I2cStatus::ok; ++i, rx += each)
        reads_status_ = transfer(addr7, regs + i, 1, rx, each);
    return true;
}

constexpr uint8_t kServoCount = 9;  // 8 leg servos (leg order of spec §1, front motor first) + back

// Servo pulse outputs. A width of 0 switches the output off (no pulses: the servo goes limp).
class ServoOutputs {
public:
    virtual void set_pulse_us(uint8_t channel, uint16_t width_us) = 0;
protected:
    ~ServoOutputs() = default;
};

// Non-volatile storage (EEPROM on the board, a file in the emulator).
class Storage {
public:
    virtual uint16_t size() const = 0;
    virtual bool read(uint16_t addr, uint8_t* buf, uint16_t n) = 0;
    virtual bool write(uint16_t addr, const uint8_t* buf, uint16_t n) = 0;
protected:
    ~Storage() = default;
};

enum class ResetCause : uint8_t { unknown = 0, power_on = 1, external = 2, brown_out = 3, watchdog = 4, software = 5 };

// Board services that are not peripherals.
class System {
public:
    virtual ResetCause reset_cause() const = 0;
    virtual void watchdog_kick() = 0;
    // True on the host emulator: HELLO says so, so a host never mistakes it for the robot.
    virtual bool emulated() const { return false; }
protected:
    ~System() = default;
};

}  // namespace hal
}  // namespace gl

#if defined(GAITLAB_BOUND_BOARD)
// The target binds its board at compile time (the ATmega328P, see its CMakeLists): its
// bound_board.h defines hal::Board with the same members, whose calls go straight to the
// target's drivers (no vtables, which avr-gcc keeps in RAM, and a plain call at every site),
// and the two handles below.
#include "bound_board.h"
#else
namespace gl {
namespace hal {

// Everything a target hands to the firmware core (the host emulator, the unit tests, the fuzzer:
// implementations chosen at run time).
struct Board {
    Clock& clock;
    Uart& uart;
    I2c& i2c;
    ServoOutputs& servos;
    Storage& storage;
    System& system;
};
// How a driver holds its bus and a function takes the storage (bound boards: an empty value).
using I2cHandle = I2c&;
using StorageHandle = Storage&;

}  // namespace hal
}  // namespace gl
#endif
