// Joint angle -> servo pulse, and the slew limiter that keeps every servo at a speed it can
// follow (SPEC 3: never send a step command).
#pragma once
#include <stdint.h>
#include "core/types.h"

namespace gl {

// pulse = centre + direction * us_per_rad * (angle - zero), rounded to the nearest us, ALWAYS
// clamped into [min_us, max_us] (the hard limits); NaN (angle or calibration) gives the centre,
// clamped; +-inf gives the limit on that side.
uint16_t angle_to_pulse_us(const ServoCalibration& c, float angle_rad);

// Pulse change allowed per control tick for a joint speed limit: deg/s -> us per tick.
float slew_step_us(float max_slew_deg_per_s, const ServoCalibration& c, uint32_t tick_period_us);

// Moves a pulse towards its target in whole microseconds: at most floor(max_us_per_step) per
// tick, or 1 us (the pulse quantum) when the limit is below 1 us per tick. The unused fraction
// carries over as credit (at most 1 us), so the average speed never exceeds the limit (over n
// ticks at most n * max + 1 us), slow limits progress at exactly their rate, and faster ones at
// between floor(max) and max. Every output is inside the limits (set_limits; [500, 2500] until
// set).
class SlewLimiter {
public:
    void set_limits(uint16_t min_us, uint16_t max_us);
    void set_limits(const ServoCalibration& c) { set_limits(c.min_us, c.max_us); }
    // Jump to pulse_us (clamped) without limiting: only for a servo that is not yet powered.
    void reset(uint16_t pulse_us);
    // One tick towards target_us (clamped). A non-finite or negative step holds the position.
    uint16_t step(uint16_t target_us, float max_us_per_step);
    uint16_t current() const;

private:
    uint16_t clamp(uint16_t us) const;
    uint16_t position_us_ = 1500;
    float credit_us_ = 0.0f;
    uint16_t min_us_ = 500;
    uint16_t max_us_ = 2500;
};

}  // namespace gl
