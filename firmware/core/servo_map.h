// Joint angle -> servo pulse, and the slew limiter that keeps every servo at a speed it can
// follow (spec §3: never send a step command).
#pragma once
#include <stdint.h>
#include <limits.h>
#include "core/types.h"
#include "protocol/messages.h"

namespace gl {

// pulse = centre + direction * us_per_rad * (angle - zero), rounded to the nearest us, ALWAYS
// clamped into [min_us, max_us] (the hard limits); NaN (angle or calibration) gives the centre,
// clamped; +-inf gives the limit on that side.
uint16_t angle_to_pulse_us(const ServoCalibration& c, float angle_rad);

// Pulse change allowed per slew step of tick_period_us for a joint speed limit: deg/s -> us per
// step (the firmware steps once per servo frame, kServoFramePeriodUs).
float slew_step_us(float max_slew_deg_per_s, const ServoCalibration& c, uint32_t tick_period_us);

// Integer form of the servo map (the firmware's; no float anywhere): joint angles in Q16
// radians (1/65536 rad), the calibration's wire record prepared once by prepare_servo_map.
// angle_q16_to_pulse_us gives angle_to_pulse_us of the same angle and the calibration the wire
// record stands for (both round to the nearest us) with the same hard-limit clamping: the offset
// is the exact rational |angle - zero| * scale_dus_per_rad / (10 * 65536), so they can differ by
// 1 us only where the exact value lies within us_per_rad * 2^-17 (the zero angle rounded to Q16:
// 0.005 us for the MG90S scale) plus ~1e-3 us (the float's own rounding) of a half microsecond
// (and at an exact tie below the centre, which the integer map rounds away from it).
struct ServoMapQ {
    int32_t zero_q16;  // zero_cdeg in Q16 rad
};
ServoMapQ prepare_servo_map(const proto::ServoCalWire& c);
// c: the calibration m was prepared from (centre and hard limits are read from it).
uint16_t angle_q16_to_pulse_us(const proto::ServoCalWire& c, const ServoMapQ& m, int32_t angle_q16);
// The same pulse before the clamp into [min_us, max_us]: centre_us -+ the rounded offset,
// saturated to 0..65535 (a range that holds every limit, so angle_q16_to_pulse_us is this
// clamped). An angle is within the servo's limits exactly when this lies in [min_us, max_us]:
// HOLD_POSE refuses the others, so that a pose it accepts is driven unclamped.
uint16_t angle_q16_to_unclamped_us(const proto::ServoCalWire& c, const ServoMapQ& m, int32_t angle_q16);
// The wire's 0.01 deg -> Q16 rad, rounded (|cdeg| <= 32768).
int32_t cdeg_to_q16(int32_t cdeg);
// Float radians -> Q16 (round to nearest), saturated to +-2^29 (8192 rad); NaN gives the sentinel
// kAngleNanQ16, which angle_q16_to_pulse_us maps to the centre. Cheap on the AVR: the scale
// moves the float exponent, one float -> int conversion.
constexpr int32_t kAngleNanQ16 = INT32_MIN;
int32_t angle_rad_to_q16(float angle_rad);

// The hobby servo's frame: one pulse every 20 ms, so a servo takes a new width 50 times a second
// (the ATmega328P target's Timer1 frame, the emulator's servo model).
constexpr uint32_t kServoFramePeriodUs = 20000;

// slew_step_us in Q8 (1/256 us per step), the argument of SlewLimiter::step_q8: rounded down,
// at least 1 for any positive limit, saturated at 65535 us; 0 for a non-positive or non-finite
// limit (holds the position).
uint32_t slew_step_q8(float max_us_per_step);
// The same limit in integers from the wire's units, per 20 ms servo frame (the slew limiter
// steps once per frame, with the motion: kServoFramePeriodUs): the joint speed
// limit (deg/s) through the calibration's scale (0.1 us/rad), floor in 1/256 us, at least 1 for
// a positive limit, 0 (hold) for none.
uint32_t slew_step_q8(uint16_t max_slew_deg_s, uint16_t scale_dus_per_rad);

// Moves a pulse towards its target in whole microseconds: at most floor(max_us_per_step) per
// step, or 1 us (the pulse quantum) when the limit is below 1 us per step. The unused fraction
// carries over as credit (at most 1 us), so the average speed never exceeds the limit (over n
// steps at most n * max + 1 us), slow limits progress at exactly their rate, and faster ones at
// between floor(max) and max.
//
// SlewCore is the motion alone, without limits: the caller keeps every target and the position
// inside the hard limits itself. The firmware does (its targets come out of the servo map,
// clamped into the calibration's limits, and a new calibration pulls the position in with
// clamp_to), which saves each of its nine channels a copy of limits cfg_.servo already holds.
class SlewCore {
public:
    // Starts at 0 us: meaningless until reset() (a zero pattern, so an array of them needs no
    // initialiser in RAM).
    SlewCore() = default;
    // Jump to pulse_us without limiting: only for a servo that is not yet powered.
    void reset(uint16_t pulse_us) {
        position_us_ = pulse_us;
        credit_q8_ = 0;
    }
    // One tick towards target_us; max_q8_per_step = slew_step_q8(...), 1/256 us. 0 holds.
    uint16_t step_q8(uint16_t target_us, uint32_t max_q8_per_step);
    uint16_t current() const { return position_us_; }
    // New limits (min <= max) pull the position in.
    void clamp_to(uint16_t min_us, uint16_t max_us);

private:
    uint16_t position_us_ = 0;
    uint16_t credit_q8_ = 0;  // carried-over fraction, 1/256 us, at most 256 between steps
};

// SlewCore with its own hard limits: every output is inside them (set_limits; [500, 2500] until
// set), targets and resets are clamped.
class SlewLimiter : public SlewCore {
public:
    SlewLimiter();
    void set_limits(uint16_t min_us, uint16_t max_us);
    void set_limits(const ServoCalibration& c) { set_limits(c.min_us, c.max_us); }
    // Jump to pulse_us (clamped) without limiting: only for a servo that is not yet powered.
    void reset(uint16_t pulse_us) { SlewCore::reset(clamp(pulse_us)); }
    // One tick towards target_us (clamped). A non-finite or negative step holds the position.
    uint16_t step(uint16_t target_us, float max_us_per_step);
    // Same as step(target_us, max_us_per_step) with max_us_per_step = slew_step_q8(...) / 256:
    // integer only (step() itself is this with the limit converted).
    uint16_t step_q8(uint16_t target_us, uint32_t max_q8_per_step) {
        return SlewCore::step_q8(clamp(target_us), max_q8_per_step);
    }

private:
    uint16_t clamp(uint16_t us) const;
    uint16_t min_us_;
    uint16_t max_us_;
};

}  // namespace gl
