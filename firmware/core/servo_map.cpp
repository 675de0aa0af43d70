#include "core/servo_map.h"

namespace gl {
namespace {

constexpr float kPi = 3.14159265f;

// Clamp first, convert after: converting an out-of-range float to an integer is undefined.
inline uint16_t round_into(float v, uint16_t lo, uint16_t hi) {
    if (!(v >= lo)) v = lo;  // also catches NaN
    if (v > hi) v = hi;
    return static_cast<uint16_t>(v + 0.5f);
}

}  // namespace

uint16_t angle_to_pulse_us(const ServoCalibration& c, float angle_rad) {
    float v = static_cast<float>(c.centre_us) +
              static_cast<float>(c.direction) * c.us_per_rad * (angle_rad - c.zero_angle_rad);
    if (v != v) v = c.centre_us;  // NaN anywhere: hold the centre
    uint16_t p = round_into(v, c.min_us, c.max_us);
    // A corrupt calibration with min > max: never exceed max either way.
    if (p > c.max_us) p = c.max_us;
    return p;
}

float slew_step_us(float max_slew_deg_per_s, const ServoCalibration& c, uint32_t tick_period_us) {
    return max_slew_deg_per_s * (kPi / 180.0f) * c.us_per_rad *
           (static_cast<float>(tick_period_us) * 1e-6f);
}

void SlewLimiter::set_limits(uint16_t min_us, uint16_t max_us) {
    min_us_ = min_us;
    max_us_ = max_us < min_us ? min_us : max_us;
    position_us_ = clamp(position_us_);
}

uint16_t SlewLimiter::clamp(uint16_t us) const {
    if (us < min_us_) return min_us_;
    if (us > max_us_) return max_us_;
    return us;
}

void SlewLimiter::reset(uint16_t pulse_us) {
    position_us_ = clamp(pulse_us);
    credit_us_ = 0.0f;
}

uint16_t SlewLimiter::step(uint16_t target_us, float max_us_per_step) {
    const uint16_t target = clamp(target_us);
    if (target == position_us_ || !(max_us_per_step > 0.0f) ||
        max_us_per_step - max_us_per_step != 0.0f) {
        credit_us_ = 0.0f;  // holding: no credit builds up for a later jump
        return position_us_;
    }
    const uint16_t per_tick =
        max_us_per_step < 2.0f ? 1 : max_us_per_step >= 65535.0f ? 65535
                                                                  : static_cast<uint16_t>(max_us_per_step);
    credit_us_ += max_us_per_step;
    const uint16_t distance = target > position_us_ ? target - position_us_ : position_us_ - target;
    uint16_t move = per_tick < distance ? per_tick : distance;
    if (credit_us_ < move) move = static_cast<uint16_t>(credit_us_);  // 0 while credit < 1
    credit_us_ -= move;
    if (credit_us_ > 1.0f) credit_us_ = 1.0f;  // no hoarding beyond one quantum
    position_us_ = target > position_us_ ? position_us_ + move : position_us_ - move;
    position_us_ = clamp(position_us_);
    return position_us_;
}

uint16_t SlewLimiter::current() const { return position_us_; }

}  // namespace gl
