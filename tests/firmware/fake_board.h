// gl::Firmware on hand-made HAL parts, the test in charge of every call: the clock only moves
// when the test sets it, tick() and poll() run when the test calls them (the emulated board of
// board_fixture.h runs its own loop instead). For the tick's timing and the watchdog's feeding.
#pragma once
#include <doctest/doctest.h>

#include <cstring>
#include <deque>
#include <vector>

#include "core/firmware.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

namespace gl::test {

struct FakeClock final : hal::Clock {
    uint32_t now = 0;
    uint32_t micros() const override { return now; }
};

struct FakeUart final : hal::Uart {
    std::deque<uint8_t> in;
    std::vector<uint8_t> out;
    uint16_t lost = 0;  // what the next take_rx_lost() reports
    size_t read(uint8_t* buf, size_t max) override {
        size_t n = 0;
        while (n < max && !in.empty()) {
            buf[n++] = in.front();
            in.pop_front();
        }
        return n;
    }
    size_t write(const uint8_t* buf, size_t n) override {
        out.insert(out.end(), buf, buf + n);
        return n;
    }
    size_t write_space() const override { return 4096; }
    uint16_t take_rx_lost() override {
        const uint16_t n = lost;
        lost = 0;
        return n;
    }
};

// No INA219 on the bus: every address NACKs.
struct NoSensorI2c final : hal::I2c {
    hal::I2cStatus transfer(uint8_t, const uint8_t*, size_t, uint8_t*, size_t) override {
        return hal::I2cStatus::nack_address;
    }
};

struct FakeServos final : hal::ServoOutputs {
    uint16_t width[hal::kServoCount] = {};
    void set_pulse_us(uint8_t ch, uint16_t us) override {
        if (ch < hal::kServoCount) width[ch] = us;
    }
};

struct FakeStorage final : hal::Storage {
    uint8_t mem[1024];
    FakeStorage() { std::memset(mem, 0xFF, sizeof mem); }
    uint16_t size() const override { return sizeof mem; }
    bool read(uint16_t a, uint8_t* b, uint16_t n) override {
        if (a + n > sizeof mem) return false;
        std::memcpy(b, mem + a, n);
        return true;
    }
    bool write(uint16_t a, const uint8_t* b, uint16_t n) override {
        if (a + n > sizeof mem) return false;
        std::memcpy(mem + a, b, n);
        return true;
    }
};

// Counts the watchdog's kicks.
struct CountingSystem final : hal::System {
    uint64_t kicks = 0;
    hal::ResetCause reset_cause() const override { return hal::ResetCause::power_on; }
    void watchdog_kick() override { ++kicks; }
};

struct FakeBoard {
    FakeClock clock;
    FakeUart uart;
    NoSensorI2c i2c;
    FakeServos servos;
    FakeStorage storage;
    CountingSystem system;
    hal::Board board{clock, uart, i2c, servos, storage, system};
    Firmware fw{board};
    proto::FrameDecoder decoder;
    uint8_t seq = 1;

    FakeBoard() { fw.begin(); }

    // Frames the firmware sent since the last call.
    std::vector<proto::Frame> take_frames() {
        std::vector<proto::Frame> frames;
        proto::Frame f;
        for (uint8_t b : uart.out)
            if (decoder.push(b, f) == proto::FrameDecoder::Result::frame) frames.push_back(f);
        uart.out.clear();
        return frames;
    }
    // A command into the receive queue (a flush 0x00 first, as the host sends it).
    template <class M>
    void send(const M& m) {
        proto::Frame f;
        REQUIRE(proto::encode(m, f, seq++));
        uint8_t buf[proto::kMaxEncodedFrame];
        const size_t n = proto::encode_frame(f, buf, sizeof buf);
        REQUIRE(n > 0);
        uart.in.push_back(0);
        uart.in.insert(uart.in.end(), buf, buf + n);
    }
};

}  // namespace gl::test
