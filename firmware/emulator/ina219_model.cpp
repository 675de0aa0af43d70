#include "ina219_model.h"

#include <math.h>

namespace gl {
namespace emu {
namespace {

constexpr uint16_t kCnvr = 1u << 1;
constexpr uint16_t kOvf = 1u << 0;

struct AdcSetting {
    uint8_t bits;     // 9..12
    uint8_t samples;  // 1..128
};

// BADC / SADC field (datasheet table 5): 0xxx (x = 00..11) is 9..12 bit single samples (bit 2
// is ignored), 1000 is 12 bit, 1nnn averages 2^nnn 12-bit samples.
AdcSetting decode_adc(uint8_t field) {
    field &= 0x0F;
    if ((field & 0x08) == 0) return AdcSetting{static_cast<uint8_t>(9 + (field & 0x03)), 1};
    return AdcSetting{12, static_cast<uint8_t>(1u << (field & 0x07))};
}

int32_t quantise(float counts, uint8_t bits) {
    // The register keeps its LSB whatever the resolution: fewer bits means the low
    // (12 - bits) bits are always zero (steps of 2, 4, 8 LSB).
    const int32_t step = 1 << (12 - bits);
    return static_cast<int32_t>(lroundf(counts / static_cast<float>(step))) * step;
}

int32_t clamp32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

Ina219Model::Ina219Model(float shunt_ohm) : shunt_ohm_(shunt_ohm) { reset_registers(); }

void Ina219Model::reset_registers() {
    for (auto& r : regs_) r = 0;
    regs_[kConfig] = kConfigReset;
    pointer_ = 0;
}

void Ina219Model::set_present(bool present) { present_ = present; }
void Ina219Model::set_nack(bool nack) { nack_ = nack; }

void Ina219Model::set_adc_noise(float shunt_sigma_uv, float bus_sigma_mv, uint32_t seed) {
    shunt_sigma_uv_ = shunt_sigma_uv;
    bus_sigma_mv_ = bus_sigma_mv;
    rng_ = seed ? seed : 1;
}

float Ina219Model::gaussian() {
    // xorshift32 + Box-Muller: deterministic per seed, no library state shared with anyone.
    auto next = [this] {
        rng_ ^= rng_ << 13;
        rng_ ^= rng_ >> 17;
        rng_ ^= rng_ << 5;
        return (static_cast<float>(rng_ >> 8) + 0.5f) / 16777216.0f;
    };
    const float u1 = next();
    const float u2 = next();
    return sqrtf(-2.0f * logf(u1)) * cosf(6.2831853f * u2);
}

void Ina219Model::set_truth(float current_ma, float bus_v) {
    truth_ma_ = current_ma;
    truth_bus_v_ = bus_v;
    const uint8_t mode = regs_[kConfig] & 0x07;
    if (mode >= 5) convert(mode & 0x01, mode & 0x02);
}

void Ina219Model::convert(bool shunt, bool bus) {
    const uint16_t cfg = regs_[kConfig];
    if (shunt) {
        const AdcSetting s = decode_adc(static_cast<uint8_t>((cfg >> 3) & 0x0F));
        const float truth_counts = truth_ma_ * shunt_ohm_ * 100.0f;  // mA * ohm = mV; LSB 10 uV
        float sum = 0.0f;
        for (uint8_t i = 0; i < s.samples; ++i)
            sum += truth_counts + (shunt_sigma_uv_ > 0.0f ? gaussian() * shunt_sigma_uv_ / 10.0f : 0.0f);
        const int32_t full_scale = 4000 << ((cfg >> 11) & 0x03);  // 40, 80, 160, 320 mV
        const int32_t v = clamp32(quantise(sum / s.samples, s.bits), -full_scale, full_scale);
        regs_[kShunt] = static_cast<uint16_t>(static_cast<int16_t>(v));
    }
    if (bus) {
        const AdcSetting s = decode_adc(static_cast<uint8_t>((cfg >> 7) & 0x0F));
        const float truth_counts = truth_bus_v_ * 250.0f;  // LSB 4 mV
        float sum = 0.0f;
        for (uint8_t i = 0; i < s.samples; ++i)
            sum += truth_counts + (bus_sigma_mv_ > 0.0f ? gaussian() * bus_sigma_mv_ / 4.0f : 0.0f);
        const int32_t full_scale = (cfg & (1u << 13)) ? 8000 : 4000;  // 32 V or 16 V
        const int32_t v = clamp32(quantise(sum / s.samples, s.bits), 0, full_scale);
        regs_[kBus] = static_cast<uint16_t>(v << 3);
    }

    // Current and power follow every conversion from the latest shunt and bus results.
    bool overflow = false;
    const int32_t cal = regs_[kCalibration];
    const int32_t shunt_counts = static_cast<int16_t>(regs_[kShunt]);
    int32_t current = shunt_counts * cal / 4096;
    if (current > 32767 || current < -32768) {
        overflow = true;
        current = clamp32(current, -32768, 32767);
    }
    const uint32_t bus_counts = regs_[kBus] >> 3;
    uint32_t power = static_cast<uint32_t>(current < 0 ? -current : current) * bus_counts / 5000u;
    if (power > 0xFFFFu) {
        overflow = true;
        power = 0xFFFFu;
    }
    regs_[kCurrent] = static_cast<uint16_t>(static_cast<int16_t>(current));
    regs_[kPower] = static_cast<uint16_t>(power);
    regs_[kBus] = static_cast<uint16_t>((regs_[kBus] & ~0x0007u) | kCnvr | (overflow ? kOvf : 0u));
    ++conversions_;
}

bool Ina219Model::on_write(const uint8_t* data, size_t n) {
    if (!present_) return false;
    if (n == 0) return true;  // address phase: a nacking device still answers its address
    if (nack_) return false;
    if (n != 1 && n != 3) return false;
    const uint8_t r = data[0];
    if (r >= kRegCount) return false;
    pointer_ = r;
    if (n == 1) return true;
    const uint16_t value = static_cast<uint16_t>((data[1] << 8) | data[2]);
    if (r == kConfig) {
        if (value & 0x8000u) {
            reset_registers();
            pointer_ = r;
            return true;
        }
        regs_[kConfig] = value & 0x3FFFu;  // bit 14 is reserved and reads 0
        regs_[kBus] &= static_cast<uint16_t>(~kCnvr);
        const uint8_t mode = value & 0x07;
        if (mode >= 1 && mode <= 3) convert(mode & 0x01, mode & 0x02);  // triggered: one shot
        return true;
    }
    if (r == kCalibration) {
        regs_[kCalibration] = value & 0xFFFEu;  // bit 0 is read-only 0
        return true;
    }
    return false;  // shunt, bus, power, current are read-only
}

bool Ina219Model::on_read(uint8_t* data, size_t n) {
    if (!present_ || nack_) return false;
    const uint16_t v = regs_[pointer_];
    for (size_t i = 0; i < n; ++i) data[i] = (i % 2 == 0) ? static_cast<uint8_t>(v >> 8) : static_cast<uint8_t>(v);
    if (pointer_ == kPower && n > 0) regs_[kBus] &= static_cast<uint16_t>(~kCnvr);
    return true;
}

uint16_t Ina219Model::reg(uint8_t r) const { return r < kRegCount ? regs_[r] : 0; }

uint32_t Ina219Model::conversion_time_us(uint8_t adc_field) {
    static const uint16_t single[4] = {84, 148, 276, 532};
    const AdcSetting s = decode_adc(adc_field);
    if (s.samples == 1) return single[s.bits - 9];
    // Datasheet: 1.06, 2.13, 4.26, 8.51, 17.02, 34.05, 68.10 ms for 2..128 samples.
    static const uint32_t averaged[7] = {1060, 2130, 4260, 8510, 17020, 34050, 68100};
    uint8_t k = 0;
    while ((2u << k) < s.samples) ++k;
    return averaged[k];
}

}  // namespace emu
}  // namespace gl
