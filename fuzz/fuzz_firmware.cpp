// libFuzzer target: arbitrary bytes on the link into the whole firmware (frame parser, command
// handler, state machine, motion, servo output). The input is the UART byte stream; after
// every 0x00 (a frame delimiter) 10 ms of board time pass and tick() runs, so a corpus of valid
// frames drives real command sequences and trials.
//
// Oracles (beyond ASan/UBSan): every servo pulse is 0 (off) or inside the calibrated hard
// limits in force, and those limits never leave 500..2500 us.
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "core/firmware.h"

namespace {

struct FuzzClock final : gl::hal::Clock {
    uint32_t now = 0;
    uint32_t micros() const override { return now; }
};

struct FuzzUart final : gl::hal::Uart {
    const uint8_t* data = nullptr;
    size_t left = 0;
    bool stop_at_delimiter = true;
    size_t read(uint8_t* buf, size_t max) override {
        // One frame at a time: stop after each delimiter so time can pass between frames.
        size_t n = 0;
        while (n < max && left > 0) {
            uint8_t b = *data++;
            --left;
            buf[n++] = b;
            if (b == 0 && stop_at_delimiter) break;
        }
        return n;
    }
    size_t write(const uint8_t*, size_t n) override { return n; }
    size_t write_space() const override { return 128; }
    uint16_t take_rx_lost() override { return 0; }  // the input is read where it lies: none lost
};

// INA219 stand-in: a register file that reads back what was written (so begin() verifies) and
// reports a plausible bus voltage and current.
struct FuzzI2c final : gl::hal::I2c {
    uint16_t regs[6] = {0x399F, 0, (5000 / 4) << 3, 0, 0, 0};
    uint8_t ptr = 0;
    gl::hal::I2cStatus transfer(uint8_t addr, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) override {
        if (addr != 0x40) return gl::hal::I2cStatus::nack_address;
        if (tx_len >= 1) ptr = tx[0] % 6;
        if (tx_len >= 3) regs[ptr] = static_cast<uint16_t>(tx[1] << 8 | tx[2]);
        regs[4] = 2000;  // current register
        regs[3] = 500;   // power register
        for (size_t i = 0; i < rx_len; ++i) rx[i] = static_cast<uint8_t>(i % 2 ? regs[ptr] : regs[ptr] >> 8);
        return gl::hal::I2cStatus::ok;
    }
};

struct FuzzServos final : gl::hal::ServoOutputs {
    const gl::Firmware* fw = nullptr;
    void set_pulse_us(uint8_t ch, uint16_t w) override {
        if (ch >= gl::hal::kServoCount) __builtin_trap();
        if (w == 0 || fw == nullptr) return;
        const gl::proto::ServoCalWire& c = fw->config().servo[ch];
        if (c.min_us < 500 || c.max_us > 2500 || w < c.min_us || w > c.max_us) __builtin_trap();
    }
};

struct FuzzStorage final : gl::hal::Storage {
    uint8_t mem[1024];
    uint16_t size() const override { return sizeof mem; }
    bool read(uint16_t a, uint8_t* b, uint16_t n) override {
        if (a + n > sizeof mem) return false;
        memcpy(b, mem + a, n);
        return true;
    }
    bool write(uint16_t a, const uint8_t* b, uint16_t n) override {
        if (a + n > sizeof mem) return false;
        memcpy(mem + a, b, n);
        return true;
    }
};

struct FuzzSystem final : gl::hal::System {
    gl::hal::ResetCause reset_cause() const override { return gl::hal::ResetCause::power_on; }
    void watchdog_kick() override {}
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzClock clock;
    FuzzUart uart;
    FuzzI2c i2c;
    FuzzServos servos;
    FuzzStorage storage;
    memset(storage.mem, 0xFF, sizeof storage.mem);
    FuzzSystem sys;
    gl::hal::Board board{clock, uart, i2c, servos, storage, sys};
    gl::Firmware fw(board);
    servos.fw = &fw;
    fw.begin();
    uart.data = data;
    uart.left = size;
    unsigned ticks = 0;
    while (uart.left > 0) {
        fw.poll();
        clock.now += gl::kTickPeriodUs;
        fw.tick(ticks++ % gl::kTicksPerServoFrame == 0);
    }
    // Let a started trial run for a while (and the failsafe fire).
    for (int i = 0; i < 120; ++i) {
        clock.now += gl::kTickPeriodUs;
        fw.tick(ticks++ % gl::kTicksPerServoFrame == 0);
    }
    return 0;
}
