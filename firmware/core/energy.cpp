#include "core/energy.h"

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
    if (!(dt_s > 0.0f) || !finite(dt_s) || s.overflow || !finite(s.current_ma) ||
        !finite(s.power_mw)) {
        bump(rejected_);
        return;
    }
    charge_mas_ += s.current_ma * dt_s;
    energy_mj_ += s.power_mw * dt_s;
    bump(samples_);
}

}  // namespace gl
