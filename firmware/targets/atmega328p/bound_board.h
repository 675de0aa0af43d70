// hal::Board of the ATmega328P, bound at compile time (GAITLAB_BOUND_BOARD, set by this target's
// CMakeLists). Include core/hal.h, not this file: hal.h includes it, after the types it uses,
// in place of the run-time Board of interfaces.
//
// The board has one of each driver, so a member stands for the driver itself: empty, with
// static functions that call it directly (bound_board.cpp). The core keeps writing
// board_.clock.micros() as on the host, but the AVR makes a plain call instead of loading a
// vtable entry (~12 bytes of flash a call site), and the drivers need no vtables (which avr-gcc
// keeps in RAM) nor the Board its six references.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace gl {
namespace hal {

struct BoundClock {
    static uint32_t micros();
};
struct BoundUart {
    static size_t read(uint8_t* buf, size_t max);
    static size_t write(const uint8_t* buf, size_t n);
    static size_t write_space();
    static uint16_t take_rx_lost();
};
struct BoundI2c {
    static I2cStatus transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len);
    static bool start_reads(uint8_t addr7, const uint8_t* regs, uint8_t n, uint8_t each, uint8_t* rx);
    static I2cStatus reads_status();
    static void cancel_reads();
};
struct BoundServos {
    static void set_pulse_us(uint8_t channel, uint16_t width_us);
};
struct BoundStorage {
    static uint16_t size();
    static bool read(uint16_t addr, uint8_t* buf, uint16_t n);
    static bool write(uint16_t addr, const uint8_t* buf, uint16_t n);
};
struct BoundSystem {
    static ResetCause reset_cause();
    static void watchdog_kick();
    static constexpr bool emulated() { return false; }
};

struct Board {
    // constexpr: a copy (Ina219's bus) is a constant, the firmware object stays constexpr.
    static constexpr BoundClock clock{};
    static constexpr BoundUart uart{};
    static constexpr BoundI2c i2c{};
    static constexpr BoundServos servos{};
    static constexpr BoundStorage storage{};
    static constexpr BoundSystem system{};

    Board() = default;
    // board_loop.h hands the drivers over as it would to the run-time Board; they are bound
    // already, so there is nothing to keep.
    template <class... Drivers>
    constexpr explicit Board(const Drivers&...) {}
};

using I2cHandle = BoundI2c;
using StorageHandle = BoundStorage;

}  // namespace hal
}  // namespace gl
