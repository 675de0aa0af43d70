#include "core/fast_math.h"

#include <string.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define GL_FM_PROGMEM PROGMEM
#define GL_FM_READ16(p) pgm_read_word(p)
#else
#define GL_FM_PROGMEM
#define GL_FM_READ16(p) (*(p))
#endif

namespace gl {
namespace fm {
namespace {

// rsqrt start: 1/sqrt at the middle of each [i, i + 1) / 32, i = 32 .. 127, Q15 (in flash on the
// AVR). Relative error <= 0.78 %.
const uint16_t kRsqrtStart[96] GL_FM_PROGMEM = {
    32515, 32026, 31558, 31111, 30682, 30270, 29874, 29494, 29127, 28774, 28434, 28105,
    27787, 27480, 27183, 26895, 26617, 26346, 26084, 25830, 25583, 25342, 25109, 24882,
    24660, 24445, 24235, 24031, 23831, 23637, 23447, 23262, 23080, 22904, 22731, 22562,
    22396, 22235, 22077, 21922, 21770, 21621, 21476, 21333, 21193, 21056, 20921, 20789,
    20660, 20533, 20408, 20285, 20165, 20047, 19930, 19816, 19704, 19594, 19485, 19378,
    19273, 19170, 19068, 18968, 18870, 18773, 18677, 18583, 18490, 18399, 18309, 18220,
    18133, 18047, 17962, 17878, 17795, 17714, 17634, 17554, 17476, 17399, 17323, 17248,
    17174, 17100, 17028, 16957, 16886, 16817, 16748, 16680, 16613, 16546, 16481, 16416,
};

// ~pi/8 rotation: the Q16 pair closest to unit length (|.| - 1 = 1.1e-7) with an angle near
// 22.5 deg, and that pair's exact angle in Q29.
constexpr uint16_t kRotCosQ16 = 60548;
constexpr uint16_t kRotSinQ16 = 25078;
constexpr int32_t kRotQ29 = 210815070;       // atan2(25078, 60548) * 2^29 (22.4985 deg)
constexpr uint32_t kRotateAboveQ30 = 410903207;  // sin(pi/8) * 2^30
// asin(z) - z = z^3 (c1 + c2 z^2 + c3 z^4), |z| <= 0.3831 (fit error 4e-8 rad), Q17.
constexpr int16_t kAsinC1Q17 = 21849;
constexpr int16_t kAsinC2Q17 = 9690;
constexpr int16_t kAsinC3Q17 = 7271;


}  // namespace

uint32_t rsqrt_q31(uint32_t x) {
    const uint16_t x14 = static_cast<uint16_t>(x >> 16);  // Q14
    uint16_t r = GL_FM_READ16(&kRsqrtStart[(x14 >> 9) - 32]);  // Q15
    // Newton on 16 bits: r += r (1 - x r^2) / 2 (x r^2 ~ 1 keeps the products in range);
    // 0.78 % -> 1.2e-4 (with the Q15 resolution).
    uint32_t r2 = umul16(r, r);                                                   // Q30
    int32_t d = 0x10000000L - static_cast<int32_t>(mulhi_u32_u16(r2, x14));       // Q28
    const int16_t d20 = static_cast<int16_t>(d >> 8);                            // Q20
    r = static_cast<uint16_t>(r + (static_cast<int16_t>(usmul16(r, d20) >> 16) >> 5));
    // Final Newton step with the whole x, result on 32 bits: R = r + r (1 - x r^2) / 2.
    r2 = umul16(r, r);                                                            // Q30
    d = 0x10000000L - static_cast<int32_t>(mulhi_u32(x, r2));                     // Q28, |d| < 2^16
    const int16_t d26 = static_cast<int16_t>(d >> 2);                            // Q26
    const int32_t corr = usmul16(r, d26);                                         // Q41 of r d
    return (static_cast<uint32_t>(r) << 16) + ((corr >> 8) >> 3);                // + r d / 2, Q31
}

namespace {
// v = m 2^e with m in [2^31, 2^32) (v > 0).
inline uint32_t normalize32(uint32_t v, int8_t& e) {
    while (v < 0x1000000UL) { v <<= 8; e -= 8; }
    while (v < 0x80000000UL) { v <<= 1; --e; }
    return v;
}
}  // namespace

uint32_t sqrt_of_product(uint32_t a, uint32_t b) {
    if (a == 0 || b == 0) return 0;
    int8_t e = 0;
    a = normalize32(a, e);
    b = normalize32(b, e);
    uint32_t p = mulhi_u32(a, b);  // [2^30, 2^32), a b = p 2^(32 + e)
    e += 32;
    if (e & 1) { p >>= 1; ++e; }   // p in [2^29, 2^32)
    // x in [1, 4) as Q30: p = x 2^30, or x 2^28 (then x = 4 p / 2^30).
    if (p < 0x40000000UL) { p <<= 2; e -= 2; }
    // sqrt(p 2^e) = sqrt(x) 2^(15 + e/2); sqrt(x) = x / sqrt(x) as Q29.
    uint32_t s = mulhi_u32(p, rsqrt_q31(p)) ;
    int8_t sh = static_cast<int8_t>(e / 2 + 15 - 29);
    while (sh <= -8) { s >>= 8; sh += 8; }
    while (sh < 0) { s >>= 1; ++sh; }
    while (sh > 0) { s <<= 1; --sh; }
    return s;
}

void unit_q30(int32_t x, int32_t y, int32_t& c, int32_t& s) {
    uint32_t ax = x < 0 ? 0UL - static_cast<uint32_t>(x) : static_cast<uint32_t>(x);
    uint32_t ay = y < 0 ? 0UL - static_cast<uint32_t>(y) : static_cast<uint32_t>(y);
    uint32_t m = ax > ay ? ax : ay;
    if (m == 0) { c = 0x40000000L; s = 0; return; }
    // Scale both so the larger lies in [2^30, 2^31).
    if (m >= 0x80000000UL) { ax >>= 1; ay >>= 1; m >>= 1; }
    while (m < 0x400000UL) { ax <<= 8; ay <<= 8; m <<= 8; }
    while (m < 0x40000000UL) { ax <<= 1; ay <<= 1; m <<= 1; }
    // n2 = |v|^2 / 2^32 in [2^28, 2^31): hi^2 + 2 hi lo / 2^16 per component.
    const uint16_t hx = static_cast<uint16_t>(ax >> 16), hy = static_cast<uint16_t>(ay >> 16);
    const uint32_t n2 = umul16(hx, hx) + umul16(hy, hy) +
                        (umul16(hx, static_cast<uint16_t>(ax)) >> 15) +
                        (umul16(hy, static_cast<uint16_t>(ay)) >> 15);
    // With x = n2 / 2^28 in [1, 4): |v| = sqrt(x) 2^30, v / |v| (Q30) = a R / 2^31.
    // With x = n2 / 2^30 in [1, 2): |v| = sqrt(x) 2^31, v / |v| (Q30) = a R / 2^32.
    uint32_t cx, cy;
    if (n2 < 0x40000000UL) {
        const uint32_t r = rsqrt_q31(n2 << 2);
        cx = mulhi_u32(ax, r) << 1;
        cy = mulhi_u32(ay, r) << 1;
    } else {
        const uint32_t r = rsqrt_q31(n2);
        cx = mulhi_u32(ax, r);
        cy = mulhi_u32(ay, r);
    }
    c = x < 0 ? -static_cast<int32_t>(cx) : static_cast<int32_t>(cx);
    s = y < 0 ? -static_cast<int32_t>(cy) : static_cast<int32_t>(cy);
}

int32_t angle_of_unit_q29(int32_t c, int32_t s) {
    uint32_t ax = c < 0 ? 0UL - static_cast<uint32_t>(c) : static_cast<uint32_t>(c);
    uint32_t ay = s < 0 ? 0UL - static_cast<uint32_t>(s) : static_cast<uint32_t>(s);
    const bool swapped = ay > ax;
    if (swapped) { const uint32_t t = ax; ax = ay; ay = t; }
    // Now the angle phi of (ax, ay) is in [0, pi/4] and ay = sin(phi).
    int32_t base = 0;
    int32_t z = static_cast<int32_t>(ay);  // Q30
    if (ay > kRotateAboveQ30) {
        // sin(phi - rot), phi - rot in [-pi/8, pi/8].
        z = static_cast<int32_t>(mulhi_u32_u16(ay, kRotCosQ16)) -
            static_cast<int32_t>(mulhi_u32_u16(ax, kRotSinQ16));
        base = kRotQ29;
    }
    // asin(z) = z + z^3 (c1 + c2 z^2 + c3 z^4), rounded at each step; |z| < 2^29 so z << 2
    // keeps the sign.
    const int16_t z16 = static_cast<int16_t>((static_cast<uint32_t>(z << 2) + 0x8000UL) >> 16);  // Q16
    const int16_t z2 = static_cast<int16_t>((smul16(z16, z16) + 0x8000L) >> 16);                  // Q16
    int16_t p = static_cast<int16_t>(kAsinC2Q17 + ((smul16(z2, kAsinC3Q17) + 0x8000L) >> 16));   // Q17
    p = static_cast<int16_t>(kAsinC1Q17 + ((smul16(z2, p) + 0x8000L) >> 16));                     // Q17
    const int16_t z2p = static_cast<int16_t>((static_cast<uint32_t>(smul16(z2, p) << 3) + 0x8000UL) >> 16);  // Q20
    int32_t phi = base + (z >> 1) + (mulhi_s32_s16(z, z2p) >> 5);                          // Q29
    if (swapped) phi = kHalfPiQ29 - phi;
    if (c < 0) phi = kPiQ29 - phi;
    return s < 0 ? -phi : phi;
}

}  // namespace fm
}  // namespace gl
