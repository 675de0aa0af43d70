// Fixed-point helpers for the ATmega328P (no FPU, no hardware divide, 8x8 multiplier): the IK's
// square root and atan2 on 16-bit mantissas, without a library division or a 32x32 product.
// Every function here is exact integer arithmetic, so the host computes bit for bit what the AVR
// computes.
//
// Angles are Q20 radians in an int32 (pi = 3294199): the tables hold Q16, the finer unit keeps
// pi (and so the mirror symmetries atan2(y, -x) = pi - atan2(y, x)) exact to 4e-7 rad.
// Accuracy (tests/firmware/test_fast_math.cpp sweeps them): atan2_q20 within 7e-5 rad of
// atan2 for any non-zero int16 vector, sqrt_of_product within 1e-4 relative.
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

namespace detail {
// NOLINTNEXTLINE(bugprone-dynamic-static-initializers): a declaration; the constant table is in fast_math.cpp
extern const uint16_t kSqrtTable[33] GL_FLASH;  // sqrt(1 + i / 32), Q15 (fast_math.cpp)
constexpr uint16_t kSqrt2Q15 = 46341;

// Table value at pos: entry pos / 1024, the low 10 bits interpolate; the direction is known at
// compile time (no branch). Inlined: a call costs as much as the arithmetic.
template <bool kRising>
__attribute__((always_inline)) inline uint16_t interpolate(const uint16_t* table, uint16_t pos) {
    const uint16_t* p = table + (pos >> 10);
    uint16_t lo, hi;
    flash_read_u16_pair(p, lo, hi);
    const uint16_t frac = static_cast<uint16_t>(pos & 1023u);
    // (step * frac) >> 10 via the middle bytes: -Os compiles a 32-bit shift by 10 into a loop.
    const uint16_t step = static_cast<uint16_t>(kRising ? hi - lo : lo - hi);
    const uint16_t mid = static_cast<uint16_t>(umul16(step, frac) >> 8);
    const uint16_t part = static_cast<uint16_t>(mid >> 2);
    return static_cast<uint16_t>(kRising ? lo + part : lo - part);
}

// v = m 2^e with m in [2^15, 2^16) (v > 0, low bits truncated): shifted left until the top bit
// of the high word is set, tested on that byte (a 32-bit compare per step costs more).
__attribute__((always_inline)) inline uint16_t mantissa16(uint32_t v, int8_t& exponent) {
    int8_t e = static_cast<int8_t>(exponent + 16);
    if (v < 0x10000UL) {
        v <<= 16;
        e = static_cast<int8_t>(e - 16);
    }
    if (v < 0x1000000UL) {
        v <<= 8;
        e = static_cast<int8_t>(e - 8);
    }
    while (!(static_cast<uint8_t>(v >> 24) & 0x80u)) {
        v <<= 1;
        --e;
    }
    exponent = e;
    return static_cast<uint16_t>(v >> 16);
}

}  // namespace detail

// sqrt(a * b) ~ m 2^exponent with the mantissa m in [2^15, 2^16) (0 with exponent 0 if a or b is
// 0): both cut to 16-bit mantissas, then an interpolated table; relative error < 1e-4.
// Inline: the IK calls it from one place, and the call would cost a tenth of its time.
__attribute__((always_inline)) inline uint16_t sqrt_of_product(uint32_t a, uint32_t b, int8_t& exponent) {
    exponent = 0;
    if (a == 0 || b == 0) return 0;
    int8_t e = 0;
    const uint16_t ma = detail::mantissa16(a, e);
    const uint16_t mb = detail::mantissa16(b, e);
    uint32_t p = umul16(ma, mb);  // [2^30, 2^32), a b ~ p 2^e
    if (!(p & 0x80000000UL)) {
        p <<= 1;
        --e;
    }
    // a b = x 2^k with x = p / 2^31 in [1, 2), k = 31 + e.
    int8_t k = static_cast<int8_t>(31 + e);
    const uint16_t p16 = static_cast<uint16_t>(p >> 16);
    uint16_t s = detail::interpolate<true>(detail::kSqrtTable,
                                           static_cast<uint16_t>(p16 & 0x7FFFu));  // sqrt(x), Q15
    if (k & 1) {  // sqrt(2 x) < 2 still fits Q15 in 16 bits
        // (s sqrt2 + 2^14) >> 15 from the high word and bit 15: -Os compiles a 32-bit shift by
        // 15 into a 15-step loop.
        const uint32_t r = umul16(s, detail::kSqrt2Q15) + 0x4000u;
        s = static_cast<uint16_t>(static_cast<uint16_t>(r >> 16) * 2u + (static_cast<uint16_t>(r) >> 15));
        --k;
    }
    exponent = static_cast<int8_t>(k / 2 - 15);  // k even: k / 2 exact for negative k too
    return s;
}

// floor(a b / 2^30) for a b < 2^62, from four 16x16 products: no 64-bit library code on the
// AVR. The configuration paths' fixed-point scaling.
uint32_t mul_q30(uint32_t a, uint32_t b);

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
