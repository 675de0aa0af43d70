// Fixed-point helpers for the ATmega328P (no FPU, no hardware divide, 8x8 multiplier): the IK's
// square roots and atan2 without a single division or 64-bit product. Every function here is
// exact integer arithmetic, so the host computes bit for bit what the AVR computes.
//
// Q formats: Qn means value * 2^n. Angles are Q29 radians (pi = 1686629713 fits an int32).
// Accuracy (tests/firmware_core/test_fast_math.cpp sweeps them): atan2_q29 within 3e-6 rad of
// atan2 for any non-zero int32 vector, all quadrants and axes included.
#pragma once
#include <stdint.h>
#include <string.h>

namespace gl {
namespace fm {

constexpr int32_t kPiQ29 = 1686629713;      // round(pi * 2^29)
constexpr int32_t kHalfPiQ29 = 843314857;   // round(pi/2 * 2^29)

// 16x16 -> 32 products. On the AVR the operands are hidden from the optimiser: otherwise
// avr-gcc sometimes widens them back into a 32x32 __mulsi3 (~4x the cost of __umulhisi3).
#if defined(__AVR__)
#define GL_FM_OPAQUE(v) __asm__("" : "+r"(v))
#else
#define GL_FM_OPAQUE(v) (void)0
#endif
#define GL_FM_INLINE inline __attribute__((always_inline))
inline uint32_t umul16(uint16_t a, uint16_t b) {
    GL_FM_OPAQUE(a);
    GL_FM_OPAQUE(b);
    return static_cast<uint32_t>(a) * b;
}
inline int32_t smul16(int16_t a, int16_t b) {
    GL_FM_OPAQUE(a);
    GL_FM_OPAQUE(b);
    return static_cast<int32_t>(a) * b;
}
inline int32_t usmul16(uint16_t a, int16_t b) {
    GL_FM_OPAQUE(a);
    GL_FM_OPAQUE(b);
    return static_cast<int32_t>(a) * b;
}

// (a * b) >> 16 for 32-bit a and 16-bit b: two 16x16 products (floor, exact to 1 LSB).
inline uint32_t mulhi_u32_u16(uint32_t a, uint16_t b) {
    return umul16(static_cast<uint16_t>(a >> 16), b) + (umul16(static_cast<uint16_t>(a), b) >> 16);
}
inline int32_t mulhi_s32_s16(int32_t a, int16_t b) {
    return smul16(static_cast<int16_t>(a >> 16), b) + (usmul16(static_cast<uint16_t>(a), b) >> 16);
}
// (a * b) >> 32 for unsigned 32-bit a and b: three 16x16 products (the low x low one dropped),
// at most 2 LSB below the exact floor. avr-gcc's 64-bit multiply costs ~300 cycles.
GL_FM_INLINE uint32_t mulhi_u32(uint32_t a, uint32_t b) {
    const uint16_t ah = static_cast<uint16_t>(a >> 16), al = static_cast<uint16_t>(a);
    const uint16_t bh = static_cast<uint16_t>(b >> 16), bl = static_cast<uint16_t>(b);
    return umul16(ah, bh) + (umul16(ah, bl) >> 16) + (umul16(al, bh) >> 16);
}

// 1/sqrt(x) for x in [1, 4) given as Q30 (2^30 .. 2^32 - 1); result Q31 in (2^30, 2^31]:
// a 96-entry table start (0.8 %), a 16-bit Newton step, then one with the full 32-bit x
// (relative error < 2e-8).
uint32_t rsqrt_q31(uint32_t x_q30);

// sqrt(a * b) for a, b >= 0 (full 32-bit range, result < 2^32), relative error < 1e-8.
uint32_t sqrt_of_product(uint32_t a, uint32_t b);

// Unit vector of (x, y) as Q30 (c, s); (0, 0) gives (1, 0). Length 1 within 1e-8 relative.
void unit_q30(int32_t x, int32_t y, int32_t& c, int32_t& s);

// Angle of a unit vector given as Q30 components (length 1 within ~1e-6 for full accuracy;
// a length error e adds at most 0.42 e rad), Q29 radians in [-pi, pi]: octant reduction, a
// ~pi/8 rotation and asin(z) = z + z^3 (c1 + c2 z^2 + c3 z^4) on |z| <= sin(pi/8) (fit error
// 4e-8 rad; with the Q16/Q17 arithmetic within 1e-6 rad).
int32_t angle_of_unit_q29(int32_t c, int32_t s);

// atan2(y, x) in Q29 radians, [-pi, pi] (atan2(0, 0) = 0, atan2(0, -x) = +pi).
inline int32_t atan2_q29(int32_t y, int32_t x) {
    int32_t c, s;
    unit_q30(x, y, c, s);
    return angle_of_unit_q29(c, s);
}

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
