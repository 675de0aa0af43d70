#include "sim_ina219.h"

#include <cmath>

namespace gl::emu {

SimIna219::SimIna219(Ina219Model& model, const SimServos& servos, const PowerModelParams& params)
    : model_(model), servos_(servos), params_(params), rng_(params.seed) {}

float SimIna219::servo_current_ma() const {
    float ma = 0.0f;
    for (const ServoState& s : servos_.states()) {
        if (!s.powered()) continue;
        ma += params_.hold_ma_per_servo + params_.ma_per_deg_s * std::fabs(s.speed_deg_s);
        if (s.stalled()) ma += params_.stall_ma_per_servo;
    }
    return ma;
}

void SimIna219::update(uint64_t t_us) {
    last_ma_ = source_ ? source_(t_us) : params_.idle_ma + servo_current_ma();
    last_bus_v_ = params_.supply_v - last_ma_ * 1e-3f * params_.internal_ohm;
    const float measured = last_ma_ + (params_.noise_ma > 0.0f ? noise_(rng_) * params_.noise_ma : 0.0f);
    model_.set_truth(measured, last_bus_v_);
}

}  // namespace gl::emu
