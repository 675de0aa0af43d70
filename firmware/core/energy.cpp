#include "core/energy.h"

#include "core/fast_math.h"

namespace gl {
namespace {
inline bool finite(float v) { return v - v == 0.0f; }
inline void bump(uint16_t& n) {
    if (n != 0xFFFFu) ++n;
}
}  // namespace

void EnergyIntegrator::reset() {
    charge_mas_ = 0.0f;
    energy_mj_ = 0.0f;
    samples_ = 0;
    rejected_ = 0;
}

void EnergyIntegrator::add(const Ina219::Sample& s, float dt_s) {
    if (!(dt_s > 0.0f) || !finite(dt_s) || s.overflow || !finite(s.current_ma) || !finite(s.power_mw)) {
        bump(rejected_);
        return;
    }
    charge_mas_ += s.current_ma * dt_s;
    energy_mj_ += s.power_mw * dt_s;
    bump(samples_);
}

// Out of line: the charge and the energy each add one sample per tick.
__attribute__((noinline)) void EnergyCounter::Sum::add_q8(int32_t v) {
    // v within +-2^31: split into whole units (floor) and the fraction, then saturate.
    const int32_t w = v >> 8;  // arithmetic shift: floor
    const uint16_t f = static_cast<uint16_t>(frac + (v & 0xFF));
    const int32_t carry = f >> 8;
    frac = static_cast<uint8_t>(f);
    const int32_t inc = w + carry;
    // Saturating: on overflow the sum sticks at the end of the range inc points to (the
    // overflow flag of the one addition, where two range tests cost 32-bit constants).
    if (__builtin_add_overflow(whole, inc, &whole)) whole = inc > 0 ? 0x7FFFFFFFL : -0x7FFFFFFFL - 1;
}

int32_t EnergyCounter::Sum::units() const {
    // whole + frac/256 truncated toward zero: negative values with a fraction round up.
    return whole < 0 && frac ? whole + 1 : whole;
}

void EnergyCounter::reset(float current_lsb_ma, float dt_s) { reset_q8(charge_factor_q8(current_lsb_ma, dt_s)); }

void EnergyCounter::reset_q8(uint16_t charge_factor_q8) {
    *this = EnergyCounter();  // every total and count zero, in one clearing loop
    charge_factor_q8_ = charge_factor_q8;
}

void EnergyCounter::add(const Ina219::RawSample& s) {
    if (s.overflow()) {
        bump(rejected_);
        return;
    }
    charge_.add_q8(static_cast<int32_t>(s.current) * static_cast<int32_t>(charge_factor_q8_));
    // |I| V < 2^15 * 2^13: one 16x16 product (the bus register's voltage is its top 13 bits).
    const uint16_t i = static_cast<uint16_t>(s.current < 0 ? -static_cast<int32_t>(s.current) : s.current);
    energy_.add_q8(static_cast<int32_t>(fm::umul16(i, static_cast<uint16_t>(s.bus >> 3))));
    bump(samples_);
}

}  // namespace gl
