#include "core/ina219.h"

#include <math.h>

#include "core/fast_math.h"

namespace gl {

namespace {
// A register as the chip sends it: big-endian.
uint16_t be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
}  // namespace

bool Ina219::write_reg(uint8_t reg, uint16_t value) {
    const uint8_t tx[3] = {reg, static_cast<uint8_t>(value >> 8), static_cast<uint8_t>(value)};
    status_ = bus_.transfer(address(), tx, 3, nullptr, 0);
    return status_ == hal::I2cStatus::ok;
}

bool Ina219::read_reg(uint8_t reg, uint16_t& value) {
    uint8_t rx[2] = {0, 0};
    status_ = bus_.transfer(address(), &reg, 1, rx, 2);
    if (status_ != hal::I2cStatus::ok) return false;
    value = be16(rx);
    return true;
}

bool Ina219::begin(float shunt_ohm, float max_expected_a) {
    const ina219::Calibration c = ina219::calibration_for(shunt_ohm, max_expected_a);
    if (c.zero_reg) calibration_ = 0;
    if (!c.ok) return false;
    return program(c.reg, c.lsb_ma, c.dma_q16);
}

bool Ina219::program(uint16_t reg, float lsb_ma, uint32_t dma_q16) {
    calibration_ = reg;
    current_lsb_ma_ = lsb_ma;
    current_dma_q16_ = dma_q16;

    using namespace ina219;
    if (!write_reg(kRegConfig, kConfig16V320mV12Bit)) return false;
    if (!write_reg(kRegCalibration, calibration_)) return false;
    uint16_t config = 0, cal_back = 0;
    if (!read_reg(kRegConfig, config) || !read_reg(kRegCalibration, cal_back)) return false;
    return config == kConfig16V320mV12Bit && cal_back == calibration_;
}

bool Ina219::read_raw(RawSample& out) {
    using namespace ina219;
    uint16_t bus = 0, current = 0;
    if (!read_reg(kRegBusVoltage, bus) || !read_reg(kRegCurrent, current)) return false;
    out.bus = bus;
    out.current = static_cast<int16_t>(current);
    return true;
}

namespace {
// start_sample()'s registers, in the order of sample_rx_.
const uint8_t kSampleRegs[2] = {ina219::kRegBusVoltage, ina219::kRegCurrent};
}  // namespace

bool Ina219::start_sample() {
    static_assert(sizeof sample_rx_ == 2 * sizeof kSampleRegs, "two bytes per register read");
    if (bus_.start_reads(address(), kSampleRegs, sizeof kSampleRegs, 2, sample_rx_)) return true;
    status_ = hal::I2cStatus::busy;
    return false;
}

hal::I2cStatus Ina219::take_sample(RawSample& out) {
    status_ = bus_.reads_status();
    if (status_ == hal::I2cStatus::busy) {
        bus_.cancel_reads();
        status_ = hal::I2cStatus::timeout;
    }
    if (status_ != hal::I2cStatus::ok) return status_;
    out.bus = be16(sample_rx_);
    out.current = static_cast<int16_t>(be16(sample_rx_ + 2));
    return status_;
}

Ina219::Sample Ina219::to_sample(const RawSample& r) const {
    using namespace ina219;
    Sample out;
    out.bus_mv = static_cast<float>(r.bus >> 3) * kBusLsbMv;
    out.current_ma = static_cast<float>(r.current) * current_lsb_ma_;
    out.power_mw = fabsf(out.current_ma) * out.bus_mv * 1e-3f;
    out.overflow = r.overflow();
    return out;
}

bool Ina219::read(Sample& out) {
    RawSample r;
    if (!read_raw(r)) return false;
    out = to_sample(r);
    return true;
}

int16_t Ina219::current_dma(int16_t raw) const { return ina219::current_dma(raw, current_dma_q16_); }

int32_t Ina219::raw_current_limit(float ma) const {
    if (!(current_lsb_ma_ > 0.0f)) return 0x7FFFFFFFL;
    const float r = floorf(ma / current_lsb_ma_);  // raw > r <=> raw * lsb > ma
    if (!(r < 2.0e9f)) return 0x7FFFFFFFL;
    if (!(r > -2.0e9f)) return -0x7FFFFFFFL;
    return static_cast<int32_t>(r);
}

bool Ina219::calibration_intact() {
    uint16_t cal = 0;
    return read_reg(ina219::kRegCalibration, cal) && cal == calibration_ && cal != 0;
}

}  // namespace gl
