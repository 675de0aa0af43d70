// The prediction side of the pulse-train test: the very same gl::Firmware, built for the host,
// on a scripted HAL whose clock the test sets to the simulated board's tick times. Fed the same
// commands, it says which pulse widths the scheduler, IK, servo map and slew limiter must produce
// at every tick.
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "core/firmware.h"
#include "ina219_model.h"

namespace gl::hil::test {

class FirmwarePredictor {
public:
    FirmwarePredictor();
    ~FirmwarePredictor();
    void set_time_us(uint32_t t) { clock_.now = t; }
    // Delivers a command frame and runs poll() (its reply is discarded).
    void command(const proto::Frame& f);
    void tick(bool frame_start);
    std::array<uint16_t, hal::kServoCount> widths() const { return servos_.width; }
    proto::DeviceState state() const { return fw_->state(); }

private:
    struct Clock final : hal::Clock {
        uint32_t now = 0;
        uint32_t micros() const override { return now; }
    };
    struct Uart final : hal::Uart {
        std::deque<uint8_t> in;
        size_t read(uint8_t* buf, size_t max) override;
        size_t write(const uint8_t*, size_t n) override { return n; }
        size_t write_space() const override { return 4096; }
        uint16_t take_rx_lost() override { return 0; }  // an unbounded queue loses nothing
    };
    struct I2c final : hal::I2c {
        emu::Ina219Model model;
        hal::I2cStatus transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) override;
    };
    struct Servos final : hal::ServoOutputs {
        std::array<uint16_t, hal::kServoCount> width{};
        void set_pulse_us(uint8_t ch, uint16_t us) override {
            if (ch < hal::kServoCount) width[ch] = us;
        }
    };
    struct Storage final : hal::Storage {
        std::vector<uint8_t> mem = std::vector<uint8_t>(1024, 0xFF);  // a blank EEPROM
        uint16_t size() const override { return 1024; }
        bool read(uint16_t a, uint8_t* b, uint16_t n) override;
        bool write(uint16_t a, const uint8_t* b, uint16_t n) override;
    };
    struct System final : hal::System {
        hal::ResetCause reset_cause() const override { return hal::ResetCause::power_on; }
        void watchdog_kick() override {}
    };

    Clock clock_;
    Uart uart_;
    I2c i2c_;
    Servos servos_;
    Storage storage_;
    System system_;
    hal::Board board_;
    std::unique_ptr<Firmware> fw_;
};

}  // namespace gl::hil::test
