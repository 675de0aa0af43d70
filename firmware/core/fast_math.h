// Fixed-point helpers for the ATmega328P (no FPU, no hardware divide, 8x8 multiplier): the IK's
// square root and atan2 on 16-bit mantissas, without a library division or a 32x32 product.
// Every function here is exact integer arithmetic, so the host computes bit for bit what the AVR
// computes.
//
// Angles are Q20 radians in an int32 (pi = 3294199): the tables hold Q16, the finer unit keeps
// pi (and so the mirror symmetries atan2(y, -x) = pi - atan2(y, x)) exact to 4e-7 rad. Accuracy (tests/firmware_core/
// test_fast_math.cpp sweeps them): atan2_q20 within 7e-5 rad of atan2 for any non-zero int16
// vector, sqrt_of_product within 5e-5 relative.
#pragma once
#include <stdint.h>
#include <string.h>

#include "core/avr_port.h"

namespace gl {
namespace fm {

constexpr int32_t kPiQ20 = 3294199;      // round(pi * 2^20)
constexpr int32_t kHalfPiQ20 = 1647099;  // round(pi/2 * 2^20)
constexpr int32_t kTwoPiQ20 = 6588397;   // round(2 pi * 2^20)

// 16x16 -> 32 product (inline MULs on the AVR, see core/avr_port.h).
__attribute__((always_inline)) inline uint32_t umul16(uint16_t a, uint16_t b) { return mul_u16(a, b); }

// sqrt(a * b) ~ m 2^exponent with the mantissa m in [2^15, 2^16) (0 with exponent 0 if a or b is
// 0): both cut to 16-bit mantissas, then an interpolated table; relative error < 5e-5.
uint16_t sqrt_of_product(uint32_t a, uint32_t b, int8_t& exponent);

// atan2(y, x) in Q20 radians, [-pi, pi] (atan2(0, 0) = 0, atan2(0, -x) = +pi): octant reduction,
// the ratio through an interpolated reciprocal, an interpolated atan table. 16-bit inputs: the
// caller scales a wider vector into int16 (the angle only depends on the direction).
int32_t atan2_q20(int16_t y, int16_t x);

// Float <-> fixed without a float multiply: v * 2^shift by moving the exponent, rounded to
// nearest. exp_add = (shift + 1) << 23 (precomputed: a variable 32-bit shift is a loop on the
// AVR). v finite with |v| * 2^shift < 2^30; zero and subnormals give 0.
inline int32_t float_to_fixed(float v, uint32_t exp_add) {
    uint32_t b;
    memcpy(&b, &v, sizeof b);
    if ((b & 0x7F800000UL) == 0) return 0;
    b += exp_add;  // v * 2^(shift + 1)
    float w;
    memcpy(&w, &b, sizeof w);
    const int32_t t = static_cast<int32_t>(w);  // truncated toward zero
    return t >= 0 ? (t + 1) >> 1 : -((1 - t) >> 1);
}
constexpr uint32_t float_exp_add(uint8_t shift) { return static_cast<uint32_t>(shift + 1) << 23; }

// q * 2^-shift as a float (one int -> float conversion, the scale through the exponent).
template <uint8_t Shift>
inline float fixed_to_float(int32_t q) {
    if (q == 0) return 0.0f;
    float f = static_cast<float>(q);
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    b -= static_cast<uint32_t>(Shift) << 23;
    memcpy(&f, &b, sizeof f);
    return f;
}

}  // namespace fm
}  // namespace gl
