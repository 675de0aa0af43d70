#include "core/fast_math.h"

#include "core/flash_table.h"

namespace gl {
namespace fm {
namespace {

// atan(i / 64), i = 0 .. 64, Q16 radians, each lowered or raised by half the chord's sagitta
// on its segments so that linear interpolation errs both ways: within 1.7e-5 rad.
const uint16_t kAtanTable[65] GL_FLASH = {
        0,  1024,  2047,  3070,  4091,  5110,  6126,  7140,  8150,  9156, 10158, 11155, 12147,
    13134, 14114, 15088, 16055, 17016, 17968, 18913, 19850, 20779, 21699, 22611, 23513, 24406,
    25290, 26164, 27028, 27883, 28727, 29562, 30386, 31200, 32004, 32798, 33581, 34353, 35116,
    35867, 36609, 37340, 38061, 38772, 39472, 40162, 40843, 41513, 42173, 42824, 43464, 44095,
    44717, 45329, 45932, 46525, 47110, 47685, 48252, 48810, 49359, 49900, 50432, 50956, 51472,
};
constexpr uint32_t kQuarterPiQ20 = 823550;  // round(pi/4 * 2^20)

// 1 / (1 + i / 64), i = 0 .. 64, Q16 (the first clipped to 16 bits), sagitta-centred like the
// atan table: interpolated within 3.2e-5 relative, which moves an atan by at most half that
// (t atan'(t) <= 1/2).
const uint16_t kRecipTable[65] GL_FLASH = {
    65534, 64526, 63548, 62600, 61679, 60785, 59917, 59073, 58253, 57455, 56678, 55923, 55187,
    54470, 53772, 53091, 52428, 51781, 51149, 50533, 49931, 49344, 48770, 48210, 47662, 47126,
    46603, 46091, 45590, 45099, 44620, 44150, 43690, 43240, 42798, 42366, 41943, 41527, 41120,
    40721, 40329, 39945, 39568, 39199, 38836, 38479, 38130, 37786, 37449, 37117, 36792, 36472,
    36157, 35848, 35545, 35246, 34952, 34663, 34379, 34100, 33825, 33554, 33288, 33026, 32768,
};

// sqrt(1 + i / 32), i = 0 .. 32, Q15, sagitta-centred: interpolated within 2.9e-5.
const uint16_t kSqrtTable[33] GL_FLASH = {
    32768, 33277, 33777, 34270, 34756, 35236, 35708, 36175, 36636, 37091, 37541, 37985, 38424,
    38858, 39288, 39712, 40133, 40549, 40960, 41368, 41771, 42171, 42567, 42959, 43348, 43734,
    44115, 44494, 44870, 45242, 45611, 45978, 46341,
};
constexpr uint16_t kSqrt2Q15 = 46341;

// Table value at pos: entry pos / 1024, the low 10 bits interpolate; the direction is known at
// compile time (no branch). Inlined: a call costs as much as the arithmetic.
template <bool kRising>
__attribute__((always_inline)) inline uint16_t interpolate(const uint16_t* table, uint16_t pos) {
    const uint16_t* p = table + (pos >> 10);
    const uint16_t lo = flash_read_u16(p);
    const uint16_t hi = flash_read_u16(p + 1);
    const uint16_t frac = static_cast<uint16_t>(pos & 1023u);
    // (step * frac) >> 10 via the middle bytes: -Os compiles a 32-bit shift by 10 into a loop.
    if (kRising)
        return static_cast<uint16_t>(lo + (static_cast<uint16_t>(umul16(static_cast<uint16_t>(hi - lo), frac) >> 8) >> 2));
    return static_cast<uint16_t>(lo - (static_cast<uint16_t>(umul16(static_cast<uint16_t>(lo - hi), frac) >> 8) >> 2));
}

// v = m 2^e with m in [2^15, 2^16) (v > 0, low bits truncated): shifted left until the top bit
// of the high word is set, tested on that byte (a 32-bit compare per step costs more).
inline uint16_t mantissa16(uint32_t v, int8_t& exponent) {
    int8_t e = static_cast<int8_t>(exponent + 16);
    if (v < 0x10000UL) { v <<= 16; e = static_cast<int8_t>(e - 16); }
    if (v < 0x1000000UL) { v <<= 8; e = static_cast<int8_t>(e - 8); }
    while (!(static_cast<uint8_t>(v >> 24) & 0x80u)) { v <<= 1; --e; }
    exponent = e;
    return static_cast<uint16_t>(v >> 16);
}

// atan(n / m) for 0 <= n <= m, m > 0, Q20 radians in [0, pi/4]: n / m through an interpolated
// reciprocal of m's mantissa (a shift-subtract division would cost ~250 cycles on the AVR).
__attribute__((noinline)) uint32_t atan_of_ratio(uint16_t n, uint16_t m) {
    // Both scaled alike so that m fills 16 bits (n <= m keeps up).
    if (!(m & 0xFF00u)) { m = static_cast<uint16_t>(m << 8); n = static_cast<uint16_t>(n << 8); }
    while (!(m & 0x8000u)) { m = static_cast<uint16_t>(m << 1); n = static_cast<uint16_t>(n << 1); }
    // m = x 2^15 with x in [1, 2); 1/x in Q16, so n / m = n recip / 2^31.
    const uint16_t recip = interpolate<false>(kRecipTable, static_cast<uint16_t>(m << 1));
    const uint32_t prod = umul16(n, recip);
    if (prod >= 0x80000000UL) return kQuarterPiQ20;  // n / m rounds up to 1 (the chord lies above 1/x)
    const uint16_t t = static_cast<uint16_t>(static_cast<uint16_t>(prod >> 16) * 2u +
                                             (static_cast<uint16_t>(prod) >> 15));  // Q16
    const uint16_t v = interpolate<true>(kAtanTable, t);  // Q16
    // v << 4 as two 16-bit halves: -Os loops over a 32-bit shift by 4.
    return (static_cast<uint32_t>(v >> 12) << 16) | static_cast<uint16_t>(v << 4);
}

}  // namespace

uint16_t sqrt_of_product(uint32_t a, uint32_t b, int8_t& exponent) {
    exponent = 0;
    if (a == 0 || b == 0) return 0;
    int8_t e = 0;
    const uint16_t ma = mantissa16(a, e);
    const uint16_t mb = mantissa16(b, e);
    uint32_t p = umul16(ma, mb);  // [2^30, 2^32), a b ~ p 2^e
    if (!(p & 0x80000000UL)) { p <<= 1; --e; }
    // a b = x 2^k with x = p / 2^31 in [1, 2), k = 31 + e.
    int8_t k = static_cast<int8_t>(31 + e);
    const uint16_t p16 = static_cast<uint16_t>(p >> 16);
    uint16_t s = interpolate<true>(kSqrtTable, static_cast<uint16_t>(p16 & 0x7FFFu));  // sqrt(x), Q15
    if (k & 1) {  // sqrt(2 x) < 2 still fits Q15 in 16 bits
        s = static_cast<uint16_t>((umul16(s, kSqrt2Q15) + 0x4000u) >> 15);
        --k;
    }
    exponent = static_cast<int8_t>(k / 2 - 15);  // k even: k / 2 exact for negative k too
    return s;
}

int32_t atan2_q20(int16_t y, int16_t x) {
    // Only the octant (three bits) stays live across the ratio: fewer registers to save.
    uint16_t ax = static_cast<uint16_t>(x), ay = static_cast<uint16_t>(y);
    uint8_t octant = 0;
    if (x < 0) { ax = static_cast<uint16_t>(0u - ax); octant = 2; }
    if (y < 0) { ay = static_cast<uint16_t>(0u - ay); octant |= 4; }
    int32_t phi;  // Q20
    if (ay > ax) {
        phi = static_cast<int32_t>(atan_of_ratio(ax, ay));
        octant |= 1;
    } else {
        if (ax == 0) return 0;
        phi = static_cast<int32_t>(atan_of_ratio(ay, ax));
    }
    if (octant & 1) phi = kHalfPiQ20 - phi;
    if (octant & 2) phi = kPiQ20 - phi;
    return (octant & 4) ? -phi : phi;
}

}  // namespace fm
}  // namespace gl
