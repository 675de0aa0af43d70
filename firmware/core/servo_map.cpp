#include "core/servo_map.h"

#include <string.h>

#include "core/fast_math.h"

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

int32_t angle_rad_to_q16(float angle_rad) {
    uint32_t b;
    memcpy(&b, &angle_rad, sizeof b);
    const uint32_t e = b & 0x7F800000UL;
    if (e == 0x7F800000UL && (b & 0x007FFFFFUL)) return kAngleNanQ16;
    // |v| >= 2^13 rad (exponent >= 127 + 13), or infinite: saturate.
    if (e >= (127UL + 13) << 23) return (b & 0x80000000UL) ? -(1L << 29) : (1L << 29);
    return fm::float_to_fixed(angle_rad, fm::float_exp_add(16));
}

int32_t cdeg_to_q16(int32_t cdeg) {
    // cdeg pi / 18000 * 65536 = (cdeg 2^9) (pi / 18000 2^38) / 2^31, rounded.
    const uint32_t a = static_cast<uint32_t>(cdeg < 0 ? -cdeg : cdeg);
    const int32_t q = static_cast<int32_t>((fm::mul_q30(a << 9, 47975245UL) + 1) >> 1);
    return cdeg < 0 ? -q : q;
}

ServoMapQ prepare_servo_map(const proto::ServoCalWire& c) {
    ServoMapQ m;
    m.zero_q16 = cdeg_to_q16(c.zero_cdeg);
    return m;
}

uint16_t angle_q16_to_unclamped_us(const proto::ServoCalWire& c, const ServoMapQ& m, int32_t angle_q16) {
    uint16_t p = c.centre_us;  // NaN: the centre
    if (angle_q16 != kAngleNanQ16) {
        const int32_t d = angle_q16 - m.zero_q16;                   // both within +-2^29: no overflow
        const uint32_t ad = static_cast<uint32_t>(d < 0 ? -d : d);  // < 2^30
        // |d| scale / 655360 (Q16 rad times 0.1 us/rad), rounded half away from zero (the float
        // map's ties go up: the two differ only at an exact half microsecond, negative). The
        // product from two 16x16 ones (a 32-bit shift by 16 is a register move on the AVR); from
        // 2^31 on (3,276 us) it is past every limit.
        const uint16_t k = c.scale_dus_per_rad;
        const uint32_t hi = fm::umul16(static_cast<uint16_t>(ad >> 16), k);  // < 2^30
        const uint32_t lo = fm::umul16(static_cast<uint16_t>(ad), k);
        const uint32_t q = lo + (hi << 16);
        uint16_t off = 0xFFFFu;  // past the limits from any centre
        if (hi < 0x8000u && q >= lo && q < 0x80000000UL) {
            // round(q / 655360) = floor(floor((q + 327680) / 2^16) / 10); x < 2^16, where
            // x * 52429 >> 19 is floor(x / 10) exactly (52429 = 2^19 / 10 rounded up).
            const uint16_t x = static_cast<uint16_t>((q + 327680UL) >> 16);
            off = static_cast<uint16_t>(static_cast<uint16_t>(fm::umul16(x, 52429u) >> 16) >> 3);
        }
        // centre -+ off saturated to the 16-bit range, which the limits lie in: clamping it, or
        // comparing it with the limits, then gives what the exact sum would.
        if ((d < 0) != (c.direction < 0)) p = off < p ? static_cast<uint16_t>(p - off) : 0;
        else p = off < static_cast<uint16_t>(0xFFFFu - p) ? static_cast<uint16_t>(p + off) : 0xFFFFu;
    }
    return p;
}

uint16_t angle_q16_to_pulse_us(const proto::ServoCalWire& c, const ServoMapQ& m, int32_t angle_q16) {
    uint16_t p = angle_q16_to_unclamped_us(c, m, angle_q16);
    if (p < c.min_us) p = c.min_us;
    if (p > c.max_us) p = c.max_us;  // last: a corrupt calibration with min > max never exceeds max
    return p;
}

float slew_step_us(float max_slew_deg_per_s, const ServoCalibration& c, uint32_t tick_period_us) {
    return max_slew_deg_per_s * (kPi / 180.0f) * c.us_per_rad * (static_cast<float>(tick_period_us) * 1e-6f);
}

// Out of line (LTO too): inline, an array of limiters is initialised from a copy of its 8-byte
// pattern, which avr-gcc keeps in RAM.
__attribute__((noinline)) SlewLimiter::SlewLimiter() : min_us_(500), max_us_(2500) { SlewCore::reset(1500); }

void SlewLimiter::set_limits(uint16_t min_us, uint16_t max_us) {
    min_us_ = min_us;
    max_us_ = max_us < min_us ? min_us : max_us;
    clamp_to(min_us_, max_us_);
}

uint16_t SlewLimiter::clamp(uint16_t us) const {
    if (us < min_us_) return min_us_;
    if (us > max_us_) return max_us_;
    return us;
}

void SlewCore::clamp_to(uint16_t min_us, uint16_t max_us) {
    if (position_us_ < min_us) position_us_ = min_us;
    if (position_us_ > max_us) position_us_ = max_us;
}

uint32_t slew_step_q8(float max_us_per_step) {
    if (!(max_us_per_step > 0.0f) || max_us_per_step - max_us_per_step != 0.0f) return 0;
    if (max_us_per_step >= 65535.0f) return 65535UL << 8;
    const uint32_t q = static_cast<uint32_t>(max_us_per_step * 256.0f);
    return q ? q : 1;
}

uint32_t slew_step_q8(uint16_t max_slew_deg_s, uint16_t scale_dus_per_rad) {
    // deg/s pi/180 * us/rad (scale / 10) * 0.02 s * 256 = deg/s * scale * pi 256 / 9e4,
    // the constant in Q30.
    const uint32_t p = static_cast<uint32_t>(max_slew_deg_s) * scale_dus_per_rad;  // < 2^32
    if (p == 0) return 0;
    const uint32_t q = fm::mul_q30(p, 9595049UL);
    return q ? q : 1;
}

uint16_t SlewLimiter::step(uint16_t target_us, float max_us_per_step) {
    return step_q8(target_us, slew_step_q8(max_us_per_step));
}

// The position stays between where it was and the target, so a position and a target inside
// the limits keep every output inside them without a clamp here.
uint16_t SlewCore::step_q8(uint16_t target, uint32_t max_q8) {
    if (target == position_us_ || max_q8 == 0) {
        credit_q8_ = 0;  // holding: no credit builds up for a later jump
        return position_us_;
    }
    const uint16_t per_tick = max_q8 < (2UL << 8) ? 1 : static_cast<uint16_t>(max_q8 >> 8);
    uint32_t credit = credit_q8_ + max_q8;
    const uint16_t distance = target > position_us_ ? target - position_us_ : position_us_ - target;
    uint16_t move = per_tick < distance ? per_tick : distance;
    if (credit < (static_cast<uint32_t>(move) << 8))
        move = static_cast<uint16_t>(credit >> 8);  // 0 while credit < 1 us
    credit -= static_cast<uint32_t>(move) << 8;
    credit_q8_ = credit > 256 ? 256 : static_cast<uint16_t>(credit);  // no hoarding beyond one quantum
    position_us_ = target > position_us_ ? position_us_ + move : position_us_ - move;
    return position_us_;
}

}  // namespace gl
