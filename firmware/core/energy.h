// SPEC 4: charge and energy of a trial from the INA219 samples taken at a fixed interval.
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

}  // namespace gl
