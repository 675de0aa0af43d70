// The INA219 driver against a register-level fake of the chip on hal::I2c.
#include <doctest/doctest.h>

#include <limits>
#include <vector>

#include "core/ina219.h"
#include "integer_reference.h"
#include "core/energy.h"

using namespace gl;

namespace {

// Register pointer + 6 registers, as on the chip: a 1-byte write sets the pointer, a 3-byte
// write sets the register, a read returns the pointed register big-endian.
class FakeIna219 final : public hal::I2c {
public:
    uint16_t reg[6] = {0x399F, 0, 0, 0, 0, 0};  // power-on reset values
    uint8_t pointer = 0;
    std::vector<std::vector<uint8_t>> writes;  // every 3-byte register write, verbatim
    hal::I2cStatus fail_with = hal::I2cStatus::ok;
    bool ignore_calibration = false;  // a chip (or clone) that drops the calibration write
    int transfers = 0;

    hal::I2cStatus transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) override {
        ++transfers;
        if (addr7 != 0x40) return hal::I2cStatus::nack_address;
        if (fail_with != hal::I2cStatus::ok) return fail_with;
        if (tx_len >= 1) {
            if (tx[0] > 5) return hal::I2cStatus::nack_data;
            pointer = tx[0];
        }
        if (tx_len == 3) {
            writes.emplace_back(tx, tx + 3);
            const uint16_t v = static_cast<uint16_t>((tx[1] << 8) | tx[2]);
            if (pointer == 0) reg[0] = v & 0x7FFF;                         // RST self-clears
            if (pointer == 5 && !ignore_calibration) reg[5] = v & 0xFFFE;  // FS0 reads 0
        } else if (tx_len != 1 && tx_len != 0) {
            return hal::I2cStatus::bus_error;
        }
        if (rx_len > 0) {
            if (rx_len != 2) return hal::I2cStatus::bus_error;
            rx[0] = static_cast<uint8_t>(reg[pointer] >> 8);
            rx[1] = static_cast<uint8_t>(reg[pointer]);
        }
        return hal::I2cStatus::ok;
    }
};

}  // namespace

TEST_CASE("begin writes the configuration and calibration byte for byte") {
    FakeIna219 chip;
    Ina219 ina(chip);
    REQUIRE(ina.begin(0.1f, 3.2f));
    REQUIRE(chip.writes.size() == 2);
    // 16 V, PGA /8, 12-bit bus and shunt, continuous shunt + bus = 0x199F.
    CHECK(chip.writes[0] == std::vector<uint8_t>{0x00, 0x19, 0x9F});
    // current_lsb = 3.2 A / 32768 = 97.66 uA; cal = trunc(0.04096 / (97.66e-6 * 0.1)) = 4194.
    CHECK(chip.writes[1] == std::vector<uint8_t>{0x05, 0x10, 0x62});
    CHECK(ina.calibration() == 4194);
    CHECK(ina.current_lsb_ma() == doctest::Approx(3200.0 / 32768.0));
    CHECK(ina.last_status() == hal::I2cStatus::ok);
    CHECK(ina.calibration_intact());
}

TEST_CASE("begin with another shunt: 0.01 ohm, 10 A") {
    FakeIna219 chip;
    Ina219 ina(chip);
    REQUIRE(ina.begin(0.01f, 10.0f));
    // lsb = 305.18 uA, cal = trunc(0.04096 / 3.0518e-6) = 13421 -> 13420 (bit 0 does not exist).
    CHECK(ina.calibration() == 13420);
    CHECK(chip.writes[1] == std::vector<uint8_t>{0x05, 0x34, 0x6C});
}

TEST_CASE("begin fails on bad arguments, NACK and read-back mismatch") {
    FakeIna219 chip;
    Ina219 ina(chip);
    CHECK_FALSE(ina.begin(0.1f, 0.0f));
    CHECK_FALSE(ina.begin(-0.1f, 3.2f));
    CHECK_FALSE(ina.begin(0.1f, std::numeric_limits<float>::quiet_NaN()));
    CHECK_FALSE(ina.begin(0.001f, 0.01f));  // cal = 134217: does not fit the register
    CHECK(chip.transfers == 0);             // nothing sent for bad arguments
    Ina219 wrong_addr(chip, 0x41);
    CHECK_FALSE(wrong_addr.begin());
    CHECK(wrong_addr.last_status() == hal::I2cStatus::nack_address);
    chip.ignore_calibration = true;
    CHECK_FALSE(ina.begin());
    CHECK(ina.last_status() == hal::I2cStatus::ok);  // the bus worked, the chip disagreed
    CHECK_FALSE(ina.calibration_intact());
}

TEST_CASE("read converts known register values") {
    FakeIna219 chip;
    Ina219 ina(chip);
    REQUIRE(ina.begin());
    chip.reg[2] = static_cast<uint16_t>((3000u << 3) | 0x2);  // 12.000 V, CNVR set, no OVF
    chip.reg[4] = 10240;                                      // 10240 * 97.66 uA = 1000 mA
    chip.reg[3] = 600;                                        // the power register: not read
    Ina219::Sample s{};
    const int before = chip.transfers;
    REQUIRE(ina.read(s));
    CHECK(chip.transfers == before + 2);  // bus voltage and current only
    CHECK(s.bus_mv == doctest::Approx(12000.0));
    CHECK(s.current_ma == doctest::Approx(1000.0));
    CHECK(s.power_mw == doctest::Approx(12.0 * 1000.0));  // V * |I|
    CHECK_FALSE(s.overflow);

    chip.reg[4] = 0xFC00;                                  // -1024 counts: current flowing backwards
    chip.reg[2] = static_cast<uint16_t>((1u << 3) | 0x1);  // 4 mV with OVF
    REQUIRE(ina.read(s));
    CHECK(s.current_ma == doctest::Approx(-100.0));
    CHECK(s.bus_mv == doctest::Approx(4.0));
    CHECK(s.power_mw == doctest::Approx(0.004 * 100.0));  // |I|: the power register is unsigned
    CHECK(s.overflow);

    chip.reg[2] = 0xFFF8;  // full scale 8191 * 4 mV
    chip.reg[4] = 0x8000;  // most negative
    chip.reg[3] = 0xFFFF;
    REQUIRE(ina.read(s));
    CHECK(s.bus_mv == doctest::Approx(32764.0));
    CHECK(s.current_ma == doctest::Approx(-3200.0));
    CHECK(s.power_mw == doctest::Approx(32.764 * 3200.0));
}

TEST_CASE("read returns false on NACK and keeps the sample and the status") {
    FakeIna219 chip;
    Ina219 ina(chip);
    REQUIRE(ina.begin());
    chip.fail_with = hal::I2cStatus::nack_data;
    Ina219::Sample s{1.0f, 2.0f, 3.0f, true};
    CHECK_FALSE(ina.read(s));
    CHECK(ina.last_status() == hal::I2cStatus::nack_data);
    CHECK(s.bus_mv == 1.0f);
    CHECK(s.current_ma == 2.0f);
    chip.fail_with = hal::I2cStatus::timeout;
    CHECK_FALSE(ina.read(s));
    CHECK(ina.last_status() == hal::I2cStatus::timeout);
    chip.fail_with = hal::I2cStatus::ok;
    CHECK(ina.read(s));
    CHECK(ina.last_status() == hal::I2cStatus::ok);
}

TEST_CASE("a chip reset (calibration cleared) is detected") {
    FakeIna219 chip;
    Ina219 ina(chip);
    REQUIRE(ina.begin());
    CHECK(ina.calibration_intact());
    chip.reg[5] = 0;  // brown-out of the sensor
    CHECK_FALSE(ina.calibration_intact());
}

namespace {
// The chip behind a bus that runs start_reads() in the background, as the AVR's TWI handler
// does: the reads happen when the test says the bus is done (finish()), or never (a stuck bus).
class BackgroundBus final : public hal::I2c {
public:
    FakeIna219 chip;
    const uint8_t* regs = nullptr;
    uint8_t n = 0, each = 0;
    uint8_t* rx = nullptr;
    bool running = false;
    int cancels = 0;
    hal::I2cStatus transfer(uint8_t a, const uint8_t* tx, size_t tl, uint8_t* r, size_t rl) override {
        return running ? hal::I2cStatus::busy : chip.transfer(a, tx, tl, r, rl);
    }
    bool start_reads(uint8_t a, const uint8_t* rg, uint8_t k, uint8_t e, uint8_t* out) override {
        if (running || a != 0x40) return false;
        regs = rg, n = k, each = e, rx = out, running = true;
        return true;
    }
    void finish() {
        running = false;
        hal::I2c& sync = chip;  // the synchronous default: the same reads through transfer()
        sync.start_reads(0x40, regs, n, each, rx);
        status = sync.reads_status();
    }
    hal::I2cStatus reads_status() override { return running ? hal::I2cStatus::busy : status; }
    void cancel_reads() override {
        ++cancels;
        running = false;
        status = hal::I2cStatus::timeout;
    }
    hal::I2cStatus status = hal::I2cStatus::ok;
};
}  // namespace

TEST_CASE("background sampling: the two registers of read_raw, taken after the bus is done") {
    BackgroundBus bus;
    Ina219 ina(bus);
    REQUIRE(ina.begin());
    bus.chip.reg[2] = static_cast<uint16_t>((4980 / 4) << 3 | 2);  // bus voltage, CNVR
    bus.chip.reg[4] = static_cast<uint16_t>(-2048);                // current
    Ina219::RawSample want{};
    REQUIRE(ina.read_raw(want));
    const int before = bus.chip.transfers;
    REQUIRE(ina.start_sample());
    CHECK(bus.chip.transfers == before);  // nothing waited for on the bus
    CHECK(bus.n == 2);
    CHECK(bus.each == 2);
    CHECK_FALSE(ina.start_sample());  // the bus is still busy with the first
    CHECK(ina.last_status() == hal::I2cStatus::busy);
    bus.finish();
    CHECK(bus.chip.transfers == before + 2);
    Ina219::RawSample got{1, 2};
    REQUIRE(ina.take_sample(got) == hal::I2cStatus::ok);
    CHECK(got.bus == want.bus);
    CHECK(got.bus_mv() == 4980);
    CHECK(got.current == -2048);
    // The synchronous default (the emulator's bus) gives the same.
    FakeIna219 sync;
    sync.reg[2] = bus.chip.reg[2], sync.reg[4] = bus.chip.reg[4];
    Ina219 ina2(sync);
    REQUIRE(ina2.begin());
    REQUIRE(ina2.start_sample());
    Ina219::RawSample got2{};
    REQUIRE(ina2.take_sample(got2) == hal::I2cStatus::ok);
    CHECK(got2.bus == want.bus);
    CHECK(got2.current == want.current);
}

TEST_CASE("background sampling: a stuck bus is given up (timeout), a NACK is reported, the sample untouched") {
    BackgroundBus bus;
    Ina219 ina(bus);
    REQUIRE(ina.begin());
    REQUIRE(ina.start_sample());
    Ina219::RawSample s{11, 22};
    CHECK(ina.take_sample(s) == hal::I2cStatus::timeout);  // still running when taken
    CHECK(bus.cancels == 1);
    CHECK(ina.last_status() == hal::I2cStatus::timeout);
    CHECK(s.bus == 11);
    CHECK(s.current == 22);
    REQUIRE(ina.start_sample());  // the bus is free again after the cancel
    bus.chip.fail_with = hal::I2cStatus::nack_data;
    bus.finish();
    CHECK(ina.take_sample(s) == hal::I2cStatus::nack_data);
    CHECK(s.bus == 11);
}

// ---- The control tick's integer paths against the float/double definitions ---------------

TEST_CASE("Ina219 raw conversions: current_dma and the over-current limit match the float path") {
    reference::EchoBus bus;
    Ina219 ina(bus);
    REQUIRE(ina.begin());
    for (int raw = -32768; raw <= 32767; ++raw) {
        const Ina219::Sample s = ina.to_sample(Ina219::RawSample{0, static_cast<int16_t>(raw)});
        const float dma = s.current_ma * 10.0f;
        const int want = dma > 32767.0f ? 32767 : dma < -32768.0f ? -32768 : static_cast<int>(dma);
        REQUIRE(ina.current_dma(static_cast<int16_t>(raw)) == want);
    }
    const int32_t lim = ina.raw_current_limit(3000.0f);
    CHECK(lim == 30720);
    for (int raw = 30000; raw <= 32767; ++raw)
        CHECK((raw > lim) == (ina.to_sample(Ina219::RawSample{0, static_cast<int16_t>(raw)}).current_ma > 3000.0f));
    CHECK(Ina219::RawSample{(4300 / 4) << 3 | 1, 0}.bus_mv() == 4300);
    CHECK(Ina219::RawSample{(4300 / 4) << 3 | 1, 0}.overflow());
    Ina219 none(bus);  // never begun: no limit
    CHECK(none.raw_current_limit(3000.0f) == 0x7FFFFFFF);
}
