// The INA219 register model against the datasheet (SBOS448), byte by byte on its I2C surface.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "ina219_model.h"

using gl::emu::Ina219Model;

namespace {

bool write_reg(Ina219Model& m, uint8_t r, uint16_t v) {
    const uint8_t b[3] = {r, static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
    return m.on_write(b, 3);
}

uint16_t read_reg(Ina219Model& m, uint8_t r) {
    REQUIRE(m.on_write(&r, 1));
    uint8_t b[2] = {0, 0};
    REQUIRE(m.on_read(b, 2));
    return static_cast<uint16_t>((b[0] << 8) | b[1]);
}

// Config with the given PGA field (0..3), bus range and ADC fields, continuous mode 7.
uint16_t config(uint8_t pga, bool brng32, uint8_t badc = 3, uint8_t sadc = 3, uint8_t mode = 7) {
    return static_cast<uint16_t>((brng32 ? 1u << 13 : 0u) | (pga << 11) | (badc << 7) | (sadc << 3) | mode);
}

}  // namespace

TEST_CASE("INA219 model: power-on registers and the reset bit") {
    Ina219Model m;
    CHECK(read_reg(m, 0) == 0x399F);
    for (uint8_t r = 1; r <= 5; ++r) CHECK(read_reg(m, r) == 0);

    REQUIRE(write_reg(m, 0, 0x019F));
    REQUIRE(write_reg(m, 5, 4096));
    CHECK(read_reg(m, 0) == 0x019F);
    REQUIRE(write_reg(m, 0, 0x8000));  // RST
    CHECK(read_reg(m, 0) == 0x399F);   // back to default, RST self-cleared
    CHECK(read_reg(m, 5) == 0);
}

TEST_CASE("INA219 model: calibration bit 0 is read-only, measurement registers are read-only") {
    Ina219Model m;
    REQUIRE(write_reg(m, 5, 0x1235));
    CHECK(m.reg(5) == 0x1234);
    for (uint8_t r = 1; r <= 4; ++r) CHECK_FALSE(write_reg(m, r, 0x1111));
    CHECK_FALSE(write_reg(m, 6, 0));  // no such register
    const uint8_t bad_ptr = 0x07;
    CHECK_FALSE(m.on_write(&bad_ptr, 1));
    const uint8_t two[2] = {5, 0x10};
    CHECK_FALSE(m.on_write(two, 2));  // half a register write
    CHECK(m.reg(5) == 0x1234);
    // Reserved bit 14 of the configuration reads 0.
    REQUIRE(write_reg(m, 0, 0x799F));
    CHECK(m.reg(0) == 0x399F);
}

TEST_CASE("INA219 model: shunt, bus, current and power from the truth (datasheet example numbers)") {
    Ina219Model m(0.1f);
    REQUIRE(write_reg(m, 0, config(3, true)));
    REQUIRE(write_reg(m, 5, 4096));                 // Current_LSB = 0.04096 / (4096 * 0.1) = 100 uA
    m.set_truth(500.0f, 5.0f);                      // 50 mV across 0.1 ohm
    CHECK(static_cast<int16_t>(m.reg(1)) == 5000);  // 10 uV LSB
    CHECK((m.reg(2) >> 3) == 1250);                 // 4 mV LSB
    CHECK((m.reg(2) & 0x2) != 0);                   // CNVR
    CHECK((m.reg(2) & 0x1) == 0);                   // no OVF
    CHECK(static_cast<int16_t>(m.reg(4)) == 5000);  // 500 mA / 100 uA
    CHECK(m.reg(3) == 1250);                        // 2.5 W / (20 * 100 uA)

    m.set_truth(-250.0f, 5.0f);  // reverse current: two's complement
    CHECK(static_cast<int16_t>(m.reg(1)) == -2500);
    CHECK(static_cast<int16_t>(m.reg(4)) == -2500);
    CHECK(m.reg(3) == 625);

    // Reading the power register clears CNVR.
    CHECK((read_reg(m, 2) & 0x2) != 0);
    read_reg(m, 3);
    CHECK((m.reg(2) & 0x2) == 0);
}

TEST_CASE("INA219 model: calibration 0 means no current or power") {
    Ina219Model m;
    m.set_truth(800.0f, 5.0f);
    CHECK(static_cast<int16_t>(m.reg(1)) == 8000);
    CHECK(m.reg(4) == 0);
    CHECK(m.reg(3) == 0);
}

TEST_CASE("INA219 model: PGA ranges saturate the shunt register") {
    Ina219Model m(0.1f);
    const int16_t full_scale[4] = {4000, 8000, 16000, 32000};  // 40, 80, 160, 320 mV
    for (uint8_t pga = 0; pga < 4; ++pga) {
        CAPTURE(pga);
        REQUIRE(write_reg(m, 0, config(pga, true)));
        m.set_truth(5000.0f, 5.0f);  // 500 mV: beyond every range
        CHECK(static_cast<int16_t>(m.reg(1)) == full_scale[pga]);
        m.set_truth(-5000.0f, 5.0f);
        CHECK(static_cast<int16_t>(m.reg(1)) == -full_scale[pga]);
        m.set_truth(300.0f, 5.0f);  // 30 mV: inside every range
        CHECK(static_cast<int16_t>(m.reg(1)) == 3000);
    }
}

TEST_CASE("INA219 model: bus range 16 V / 32 V") {
    Ina219Model m;
    REQUIRE(write_reg(m, 0, config(3, false)));
    m.set_truth(100.0f, 20.0f);
    CHECK((m.reg(2) >> 3) == 4000);  // 16 V full scale
    REQUIRE(write_reg(m, 0, config(3, true)));
    m.set_truth(100.0f, 20.0f);
    CHECK((m.reg(2) >> 3) == 5000);
    m.set_truth(100.0f, -1.0f);
    CHECK((m.reg(2) >> 3) == 0);
}

TEST_CASE("INA219 model: current overflow sets OVF and saturates") {
    Ina219Model m(0.1f);
    REQUIRE(write_reg(m, 0, config(3, true)));
    REQUIRE(write_reg(m, 5, 16384));
    m.set_truth(3000.0f, 5.0f);  // 300 mV = 30000 counts; * 16384 / 4096 = 120000
    CHECK((m.reg(2) & 0x1) == 1);
    CHECK(static_cast<int16_t>(m.reg(4)) == 32767);
    m.set_truth(100.0f, 5.0f);  // back in range: OVF clears on the next conversion
    CHECK((m.reg(2) & 0x1) == 0);
    CHECK(static_cast<int16_t>(m.reg(4)) == 4000);
}

TEST_CASE("INA219 model: ADC resolution quantises, averaging reduces noise") {
    Ina219Model m(0.1f);
    REQUIRE(write_reg(m, 0, config(3, true, 0, 0)));  // 9-bit bus and shunt
    m.set_truth(123.4f, 5.01f);                       // 1234 shunt counts, 1252.5 bus counts
    CHECK(static_cast<int16_t>(m.reg(1)) % 8 == 0);
    CHECK(static_cast<int16_t>(m.reg(1)) == 1232);
    CHECK(((m.reg(2) >> 3) % 8) == 0);

    auto spread = [&](uint8_t sadc) {
        REQUIRE(write_reg(m, 0, config(3, true, 3, sadc)));
        m.set_adc_noise(200.0f, 0.0f, 42);  // 200 uV sigma = 20 counts
        double sum = 0, sum2 = 0;
        const int n = 400;
        for (int i = 0; i < n; ++i) {
            m.set_truth(100.0f, 5.0f);
            const double v = static_cast<int16_t>(m.reg(1));
            sum += v;
            sum2 += v * v;
        }
        const double mean = sum / n;
        CHECK(mean == doctest::Approx(1000.0).epsilon(0.01));
        return std::sqrt(sum2 / n - mean * mean);
    };
    const double single = spread(0x3);  // 12-bit, one sample
    const double avg128 = spread(0xF);  // 128 samples
    CHECK(single == doctest::Approx(20.0).epsilon(0.15));
    CHECK(avg128 < single / 5.0);  // ~ sqrt(128) = 11x less
    CHECK(Ina219Model::conversion_time_us(0x3) == 532);
    CHECK(Ina219Model::conversion_time_us(0xF) == 68100);
}

TEST_CASE("INA219 model: triggered and power-down modes convert only when told") {
    Ina219Model m(0.1f);
    REQUIRE(write_reg(m, 0, config(3, true, 3, 3, 0)));  // power-down
    m.set_truth(200.0f, 5.0f);
    CHECK(m.reg(1) == 0);
    CHECK(m.conversions() == 0);
    REQUIRE(write_reg(m, 0, config(3, true, 3, 3, 3)));  // shunt + bus, triggered: one shot now
    CHECK(static_cast<int16_t>(m.reg(1)) == 2000);
    m.set_truth(400.0f, 5.0f);  // no new conversion until retriggered
    CHECK(static_cast<int16_t>(m.reg(1)) == 2000);
    REQUIRE(write_reg(m, 0, config(3, true, 3, 3, 1)));  // shunt only
    CHECK(static_cast<int16_t>(m.reg(1)) == 4000);
    CHECK(m.conversions() == 2);
}

TEST_CASE("INA219 model: absent or nacking device") {
    Ina219Model m;
    uint8_t buf[2];
    const uint8_t ptr = 0;
    m.set_present(false);
    CHECK_FALSE(m.on_write(nullptr, 0));
    CHECK_FALSE(m.on_write(&ptr, 1));
    CHECK_FALSE(m.on_read(buf, 2));
    m.set_present(true);
    m.set_nack(true);
    CHECK(m.on_write(nullptr, 0));  // answers its address
    CHECK_FALSE(m.on_write(&ptr, 1));
    CHECK_FALSE(m.on_read(buf, 2));
    m.set_nack(false);
    CHECK(m.on_write(&ptr, 1));
}

TEST_CASE("INA219 model: long reads repeat the pointed register") {
    Ina219Model m;
    const uint8_t ptr = 0;
    REQUIRE(m.on_write(&ptr, 1));
    uint8_t buf[6] = {};
    REQUIRE(m.on_read(buf, 6));
    const std::vector<uint8_t> expect{0x39, 0x9F, 0x39, 0x9F, 0x39, 0x9F};
    CHECK(std::vector<uint8_t>(buf, buf + 6) == expect);
}
