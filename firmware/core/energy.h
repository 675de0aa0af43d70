// spec §4: charge and energy of a trial from the INA219 samples taken at a fixed interval.
#pragma once
#include <stdint.h>
#include "core/ina219.h"

namespace gl {

// Rectangle-rule integration: each sample stands for the dt_s that precedes it. Samples with
// a non-finite or non-positive dt, non-finite values, or the overflow bit set are not
// integrated (and not counted): an overflowed current/power register holds no valid value.
class EnergyIntegrator {
public:
    void reset();
    void add(const Ina219::Sample& s, float dt_s);
    float charge_mas() const { return charge_mas_; }  // sum current_mA * dt_s
    float energy_mj() const { return energy_mj_; }    // sum power_mW * dt_s
    uint16_t samples() const { return samples_; }     // integrated samples, saturating
    uint16_t rejected() const { return rejected_; }   // samples left out, saturating

private:
    float charge_mas_ = 0.0f;
    float energy_mj_ = 0.0f;
    uint16_t samples_ = 0;
    uint16_t rejected_ = 0;
};

// The same integration on the INA219's raw registers, in integers (the firmware's tick path).
// Charge: each sample adds raw current * current_lsb * dt in Q8 uAs (the factor rounded once at
// reset; exact for the firmware's 3.2 A / 0.1 ohm calibration, where it is 250, otherwise within
// 1/512 uAs per sample). Energy: spec §4's V*I, each sample adds |raw current| * raw bus voltage
// (the quantity of the chip's power register, without reading it: one register read less per
// sample) in units of 4 current_lsb dt uJ (lsb_ma mA * 4 mV * dt s). That unit is exactly
// 1/256 uJ for the firmware's calibration at 10 ms, so energy_uj() is the sum over 256: the one
// calibration this counter measures energy for (energy_scale_q16 == 65536; the firmware asserts
// it at compile time). Overflowed samples are rejected. The totals in uAs / uJ are truncated
// toward zero and saturated to int32, as the float integrator's charge_mas() * 1000 and
// energy_mj() * 1000 converted to integers.
class EnergyCounter {
public:
    // One factor: units_per_raw in Q8, rounded, saturated to [0, 65535] (0 for NaN).
    static constexpr uint16_t factor_q8(float units_per_raw) {
        // |raw| * factor stays below 2^31
        return !(units_per_raw * 256.0f > 0.0f)     ? 0
               : units_per_raw * 256.0f >= 65535.0f ? 65535
                                                    : static_cast<uint16_t>(units_per_raw * 256.0f + 0.5f);
    }
    static constexpr uint16_t charge_factor_q8(float current_lsb_ma, float dt_s) {
        return factor_q8(current_lsb_ma * dt_s * 1000.0f);
    }
    // uJ per 256 units of |raw current| * raw bus voltage (4 lsb_ma dt uJ per unit), Q16: 65536
    // for the calibration energy_uj() is exact for.
    static constexpr float energy_scale_q16(float current_lsb_ma, float dt_s) {
        return 1024.0f * current_lsb_ma * dt_s * 65536.0f;
    }
    // reset_q8(charge_factor_q8(current_lsb_ma, dt_s)).
    void reset(float current_lsb_ma, float dt_s);
    // Zero totals, the given charge factor (the firmware's is a constant).
    void reset_q8(uint16_t charge_factor_q8);
    void add(const Ina219::RawSample& s);
    int32_t charge_uas() const { return charge_.units(); }
    int32_t energy_uj() const { return energy_.units(); }  // >= 0
    uint16_t samples() const { return samples_; }
    uint16_t rejected() const { return rejected_; }

private:
    // A saturating sum in Q8 units held as whole units plus the 1/256 fraction (no 64-bit
    // arithmetic on the AVR).
    struct Sum {
        int32_t whole = 0;
        uint8_t frac = 0;  // always a non-negative fraction: value = whole + frac / 256
        void add_q8(int32_t v);
        int32_t units() const;  // truncated toward zero
    };
    Sum charge_;
    Sum energy_;
    uint16_t charge_factor_q8_ = 0;
    uint16_t samples_ = 0;
    uint16_t rejected_ = 0;
};

}  // namespace gl
