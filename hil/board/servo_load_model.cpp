#include "servo_load_model.h"

#include <algorithm>
#include <cmath>

namespace gl::hil {

void ServoLoadModel::pulse(int channel, double width_us, uint64_t cycle) {
    if (channel < 0 || channel >= 9) return;
    Channel& c = ch_[channel];
    if (c.last_cycle != 0 && cycle > c.last_cycle) {
        double dt = double(cycle - c.last_cycle) / double(f_cpu_);
        c.speed_us_per_s = dt < 0.1 ? std::fabs(width_us - c.width_us) / dt : 0.0;
    }
    c.width_us = width_us;
    c.last_cycle = cycle;
}

double ServoLoadModel::current_ma(uint64_t cycle) const {
    double ma = p_.board_ma;
    const uint64_t limp = uint64_t(0.05 * f_cpu_);
    for (const Channel& c : ch_) {
        if (c.last_cycle == 0 || cycle - c.last_cycle > limp) continue;
        ma += p_.hold_ma + p_.moving_ma * std::min(1.0, c.speed_us_per_s / p_.full_speed_us_per_s);
    }
    return ma;
}

}  // namespace gl::hil
