// INA219 high-side current/voltage monitor (TI datasheet SBOS448) on hal::I2c, shared by every
// target: the emulator and the simavr model implement the chip at register level.
// Registers are 16-bit big-endian. Write: [reg, msb, lsb]; read: write [reg], then read 2 bytes.
#pragma once
#include <stdint.h>
#include "core/hal.h"

namespace gl {

namespace ina219 {
constexpr uint8_t kRegConfig = 0x00;
constexpr uint8_t kRegShuntVoltage = 0x01;
constexpr uint8_t kRegBusVoltage = 0x02;
constexpr uint8_t kRegPower = 0x03;
constexpr uint8_t kRegCurrent = 0x04;
constexpr uint8_t kRegCalibration = 0x05;
// 16 V bus range (BRNG = 0), PGA /8 = +-320 mV (PG = 11), 12-bit bus and shunt ADC
// (BADC = SADC = 0011), continuous shunt and bus conversions (MODE = 111).
constexpr uint16_t kConfig16V320mV12Bit = (3u << 11) | (3u << 7) | (3u << 3) | 7u;  // 0x199F
constexpr uint16_t kBusOverflowBit = 0x0001;      // OVF: the power/current maths overflowed
constexpr uint16_t kBusConversionReady = 0x0002;  // CNVR
constexpr float kBusLsbMv = 4.0f;

// What Ina219::begin(shunt_ohm, max_expected_a) derives from its arguments, the same float
// operations in the same order (constexpr: the firmware's fixed shunt and range cost no float
// code at run time). ok is false where begin() rejects the arguments.
struct Calibration {
    bool ok;
    bool zero_reg;     // rejected because the register rounds to 0 (begin() then stores 0)
    uint16_t reg;      // the calibration register
    float lsb_ma;      // current LSB, mA
    uint32_t dma_q16;  // lsb_ma * 10 * 2^16, rounded (saturated)
};
constexpr Calibration calibration_for(float shunt_ohm, float max_expected_a) {
    // Datasheet 8.5.1: Cal = trunc(0.04096 / (Current_LSB * R_shunt)).
    const float lsb_a = max_expected_a / 32768.0f;
    const float cal = 0.04096f / (lsb_a * shunt_ohm);
    if (!(cal >= 1.0f && cal <= 65534.0f)) return Calibration{false, false, 0, 0.0f, 0};  // NaN, inf too
    const uint16_t reg = static_cast<uint16_t>(static_cast<uint16_t>(cal) & 0xFFFEu);     // FS0 is 0
    if (reg == 0) return Calibration{false, true, 0, 0.0f, 0};
    const float lsb_ma = lsb_a * 1000.0f;
    const float f = lsb_ma * 10.0f * 65536.0f;
    return Calibration{true, false, reg, lsb_ma,
                       f < 4.0e9f ? static_cast<uint32_t>(f + 0.5f) : static_cast<uint32_t>(0xFFFFFFFFUL)};
}
// Ina219::raw_current_limit(ma) for a current LSB of lsb_ma (> 0), at compile time.
constexpr int32_t raw_current_limit_for(float ma, float lsb_ma) {
    const float q = ma / lsb_ma;
    if (!(q < 2.0e9f)) return 0x7FFFFFFFL;
    if (!(q > -2.0e9f)) return -0x7FFFFFFFL;
    // floor: truncation, one down for a negative non-integer (|q| < 2^31 here)
    return static_cast<float>(static_cast<int32_t>(q)) > q ? static_cast<int32_t>(q) - 1 : static_cast<int32_t>(q);
}
// Current of a raw register value in 0.1 mA for the factor dma_q16 (current LSB * 10 * 2^16),
// truncated toward zero (as the float current_ma * 10 converted to an integer), saturated to
// int16. Inline, so that a factor known at compile time (the firmware's default calibration)
// folds the choice of precision away.
inline int16_t current_dma(int16_t raw, uint32_t dma_q16) {
    // The factor in Q16 (exact for the default 3.2 A range: 64000) or, for coarser LSBs, Q8.
    const bool fine = dma_q16 <= 0xFFFFu;
    const uint16_t f = static_cast<uint16_t>(fine ? dma_q16 : (dma_q16 >> 8) > 0xFFFFu ? 0xFFFFu : dma_q16 >> 8);
    const bool neg = raw < 0;
    const uint16_t mag = static_cast<uint16_t>(neg ? -static_cast<int32_t>(raw) : raw);
    uint32_t v = static_cast<uint32_t>(mag) * f;
    v = fine ? v >> 16 : v >> 8;                   // two whole-byte shifts (a variable one is a loop on the AVR)
    const uint16_t limit = neg ? 32768u : 32767u;  // int16's range
    const uint16_t q = v > limit ? limit : static_cast<uint16_t>(v);
    return static_cast<int16_t>(neg ? -static_cast<int32_t>(q) : q);
}
constexpr float kDefaultShuntOhm = 0.1f;
constexpr float kDefaultMaxExpectedA = 3.2f;
constexpr Calibration kDefaultCalibration = calibration_for(kDefaultShuntOhm, kDefaultMaxExpectedA);
static_assert(kDefaultCalibration.ok, "the default shunt and range fit the calibration register");
}  // namespace ina219

class Ina219 {
public:
    struct Sample {
        float bus_mv;      // bus voltage (load side of the shunt)
        float current_ma;  // signed: negative when current flows backwards through the shunt
        float power_mw;    // bus V * |current|: the power register's quantity, computed (not read)
        bool overflow;     // OVF: current and power are not valid
    };
    // The two registers as read (for integer processing without float arithmetic). The power
    // register is not read: its quantity, bus V * |current|, is the product of these two
    // (spec §4's V*I), and a third read would cost the bus and the tick a third more.
    struct RawSample {
        uint16_t bus;     // bus voltage register: (mV / 4) << 3 | CNVR << 1 | OVF
        int16_t current;  // current register, current_lsb_ma() per unit
        // (bus >> 3) * 4 mV: the same bits as one shift and a mask.
        uint16_t bus_mv() const { return static_cast<uint16_t>((bus >> 1) & 0xFFFCu); }
        bool overflow() const { return (bus & ina219::kBusOverflowBit) != 0; }
    };

    static constexpr uint8_t kDefaultAddress = 0x40;  // A0 = A1 = GND
    // constexpr, and all zero bytes for the default address: a firmware object holding one can
    // be a static without start-up code (.bss).
    explicit constexpr Ina219(hal::I2cHandle bus, uint8_t addr = kDefaultAddress)
        : bus_(bus), addr_xor_(static_cast<uint8_t>(addr ^ kDefaultAddress)) {}

    // Writes the configuration and the calibration trunc(0.04096 / (current_lsb * r_shunt)),
    // current_lsb = max_expected / 32768, and reads both back. False on an I2C error, a
    // read-back mismatch, or arguments whose calibration does not fit the register
    // (non-positive, non-finite, or above 0xFFFE; bit 0 of the register does not exist).
    bool begin(float shunt_ohm, float max_expected_a);
    // begin(ina219::kDefaultShuntOhm, ina219::kDefaultMaxExpectedA), calibration computed at
    // compile time.
    bool begin() {
        return program(ina219::kDefaultCalibration.reg, ina219::kDefaultCalibration.lsb_ma,
                       ina219::kDefaultCalibration.dma_q16);
    }

    // Reads bus voltage and current (power as their product). False on any I2C error (see
    // last_status()); the sample is then untouched.
    bool read(Sample& out);
    // The same registers without the conversion (read() is this plus to_sample()).
    bool read_raw(RawSample& out);
    Sample to_sample(const RawSample& r) const;
    // The same registers in the background, for the control tick: start_sample() puts the two
    // reads on the bus and returns (false, with last_status(), if the bus is still busy or the
    // reads cannot start); take_sample() gives them once the bus is done. The tick takes the
    // sample it started one tick before and starts the next, so it never waits for the bus and
    // a sample is one tick old when used. take_sample() is for a call well after the start
    // (two reads take ~0.3 ms at 400 kHz): reads still on the bus then mean a stuck bus, and
    // it gives them up (timeout). Any status but ok is the failure (also in last_status()) and
    // leaves out untouched.
    bool start_sample();
    hal::I2cStatus take_sample(RawSample& out);
    // Current of a raw register value in 0.1 mA, truncated toward zero (as the float
    // current_ma * 10 converted to an integer), saturated to int16.
    int16_t current_dma(int16_t raw) const;
    // Largest raw current register value whose current raw * current_lsb_ma() (as a float
    // product) is not above ma: raw > raw_current_limit(ma) <=> raw * lsb > ma, for threshold
    // tests on raw values. INT32_MAX before begin() succeeded.
    int32_t raw_current_limit(float ma) const;

    // True when the calibration register still holds what begin() wrote (a brown-out of the
    // chip clears it to 0, after which current and power read 0).
    bool calibration_intact();

    hal::I2cStatus last_status() const { return status_; }
    float current_lsb_ma() const { return current_lsb_ma_; }
    uint16_t calibration() const { return calibration_; }

private:
    bool program(uint16_t reg, float lsb_ma, uint32_t dma_q16);
    bool write_reg(uint8_t reg, uint16_t value);
    bool read_reg(uint8_t reg, uint16_t& value);

    hal::I2cHandle bus_;
    uint8_t address() const { return static_cast<uint8_t>(addr_xor_ ^ kDefaultAddress); }
    uint8_t addr_xor_;  // the 7-bit address XOR kDefaultAddress (0 for the usual chip)
    hal::I2cStatus status_ = hal::I2cStatus::ok;
    float current_lsb_ma_ = 0.0f;
    uint32_t current_dma_q16_ = 0;  // current_lsb_ma_ * 10 * 2^16, rounded
    uint16_t calibration_ = 0;
    uint8_t sample_rx_[4] = {};  // start_sample()'s reads: bus voltage, current
};

}  // namespace gl
