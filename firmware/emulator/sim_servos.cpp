#include "sim_servos.h"

#include <algorithm>
#include <cmath>

namespace gl::emu {

bool ServoState::stalled() const { return powered() && blocked && std::fabs(target_deg - angle_deg) > 0.5f; }

SimServos::SimServos(const ServoModelParams& params) : params_(params) {
    for (auto& s : states_) {
        s.angle_deg = params_.initial_angle_deg;
        s.target_deg = params_.initial_angle_deg;
    }
}

float SimServos::pulse_to_deg(uint16_t width_us) const {
    const float span = static_cast<float>(params_.max_pulse_us - params_.min_pulse_us);
    const float f = (static_cast<float>(width_us) - params_.min_pulse_us) / span;
    return std::clamp(f, 0.0f, 1.0f) * params_.range_deg;
}

void SimServos::set_pulse_us(uint8_t channel, uint16_t width_us) {
    if (channel >= kChannels) {
        ++bad_channel_;
        return;
    }
    ++commands_;
    ServoState& s = states_[channel];
    s.commanded_us = width_us;
    if (width_us != 0) s.target_deg = pulse_to_deg(width_us);
    if (command_hook_) command_hook_(now_us_, channel, width_us);
}

void SimServos::advance(uint64_t now_us) {
    if (!started_) {
        started_ = true;
        now_us_ = now_us;
        return;
    }
    if (now_us <= now_us_) return;
    const float dt = static_cast<float>(now_us - now_us_) * 1e-6f;
    now_us_ = now_us;
    const float max_step = params_.max_speed_deg_s * dt;
    for (auto& s : states_) {
        float step = 0.0f;
        if (s.powered() && !s.blocked) step = std::clamp(s.target_deg - s.angle_deg, -max_step, max_step);
        s.angle_deg += step;
        s.speed_deg_s = step / dt;
    }
    if (history_) history_(now_us_, states_);
}

void SimServos::all_limp() {
    for (auto& s : states_) {
        s.commanded_us = 0;
        s.speed_deg_s = 0.0f;
    }
}

}  // namespace gl::emu
