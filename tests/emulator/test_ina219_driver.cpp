// The firmware's real INA219 driver (firmware/core/ina219.h) against the register model on the
// emulated I2C bus: what the firmware will see on the emulated board.
#include <doctest/doctest.h>

#include <initializer_list>

#include "core/ina219.h"
#include "ina219_model.h"
#include "sim_i2c.h"

using gl::emu::Ina219Model;
using gl::emu::SimI2c;

TEST_CASE("INA219 driver on the model: begin writes config and calibration") {
    Ina219Model chip(0.1f);
    SimI2c bus;
    bus.attach_model(0x40, chip);
    gl::Ina219 drv(bus);
    REQUIRE(drv.begin(0.1f, 3.2f));
    CHECK(chip.reg(0) == gl::ina219::kConfig16V320mV12Bit);
    CHECK(chip.reg(5) == drv.calibration());
    CHECK(drv.calibration() == 4194);  // trunc(0.04096 / (3.2 / 32768 * 0.1)), bit 0 cleared
    CHECK(drv.calibration_intact());
}

TEST_CASE("INA219 driver: begin() with the compile-time calibration equals begin(0.1, 3.2)") {
    Ina219Model chip(0.1f);
    SimI2c bus;
    bus.attach_model(0x40, chip);
    gl::Ina219 run_time(bus), compile_time(bus);
    REQUIRE(run_time.begin(0.1f, 3.2f));
    REQUIRE(compile_time.begin());
    CHECK(compile_time.calibration() == run_time.calibration());
    CHECK(compile_time.current_lsb_ma() == run_time.current_lsb_ma());
    for (int16_t raw : std::initializer_list<int16_t>{0, 1, -1, 77, -77, 30000, -30000, 32767, -32768})
        CHECK(compile_time.current_dma(raw) == run_time.current_dma(raw));
    for (float ma : {3000.0f, 0.0f, -3000.0f, 1.0f, 3199.9f, -0.05f})
        CHECK(gl::ina219::raw_current_limit_for(ma, gl::ina219::kDefaultCalibration.lsb_ma) ==
              run_time.raw_current_limit(ma));
}

TEST_CASE("INA219 driver on the model: samples follow the truth") {
    Ina219Model chip(0.1f);
    SimI2c bus;
    bus.attach_model(0x40, chip);
    gl::Ina219 drv(bus);
    REQUIRE(drv.begin(0.1f, 3.2f));

    struct Case {
        float ma, v;
    };
    for (const Case c : {Case{120.0f, 5.0f}, Case{500.0f, 4.9f}, Case{1800.0f, 4.7f}, Case{-300.0f, 5.0f}}) {
        CAPTURE(c.ma);
        chip.set_truth(c.ma, c.v);
        gl::Ina219::Sample s{};
        REQUIRE(drv.read(s));
        CHECK_FALSE(s.overflow);
        CHECK(s.current_ma == doctest::Approx(c.ma).epsilon(0.002));
        CHECK(s.bus_mv == doctest::Approx(c.v * 1000.0f).epsilon(0.001));
        // Power register: |I| * V, LSB 20 * Current_LSB.
        CHECK(s.power_mw == doctest::Approx(std::abs(c.ma) * c.v).epsilon(0.003));
    }
}

TEST_CASE("INA219 driver on the model: overflow is flagged") {
    Ina219Model chip(0.1f);
    SimI2c bus;
    bus.attach_model(0x40, chip);
    gl::Ina219 drv(bus);
    REQUIRE(drv.begin(0.1f, 1.0f));  // Current_LSB ~30.5 uA: 1 A full scale
    chip.set_truth(2500.0f, 5.0f);   // 250 mV shunt, current register would need 81920
    gl::Ina219::Sample s{};
    REQUIRE(drv.read(s));
    CHECK(s.overflow);
}

TEST_CASE("INA219 driver on the model: absent, nacking, timing out, reset chip") {
    Ina219Model chip(0.1f);
    SimI2c bus;
    bus.attach_model(0x40, chip);
    gl::Ina219 drv(bus);

    chip.set_present(false);
    CHECK_FALSE(drv.begin());
    CHECK(drv.last_status() == gl::hal::I2cStatus::nack_address);

    chip.set_present(true);
    chip.set_nack(true);
    CHECK_FALSE(drv.begin());
    CHECK(drv.last_status() == gl::hal::I2cStatus::nack_data);

    chip.set_nack(false);
    REQUIRE(drv.begin());
    bus.inject_timeouts(1);
    gl::Ina219::Sample s{};
    CHECK_FALSE(drv.read(s));
    CHECK(drv.last_status() == gl::hal::I2cStatus::timeout);
    CHECK(drv.read(s));

    // A brown-out of the chip alone (RST) loses the calibration: the driver notices.
    const uint8_t rst[3] = {0x00, 0x80, 0x00};
    REQUIRE(chip.on_write(rst, 3));
    CHECK_FALSE(drv.calibration_intact());

    // Nothing at another address.
    gl::Ina219 other(bus, 0x41);
    CHECK_FALSE(other.begin());
    CHECK(other.last_status() == gl::hal::I2cStatus::nack_address);
}
