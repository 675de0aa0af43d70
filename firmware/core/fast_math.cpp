#include "core/fast_math.h"

#include "core/avr_port.h"

namespace gl {
namespace fm {
namespace {

// atan(i / 64), i = 0 .. 64, Q16 radians, each lowered or raised by half the chord's sagitta
// on its segments so that linear interpolation errs both ways: within 1.7e-5 rad.
const uint16_t kAtanTable[65] GL_FLASH = {
    0,     1024,  2047,  3070,  4091,  5110,  6126,  7140,  8150,  9156,  10158, 11155, 12147,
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

// atan(n / m) for 0 <= n <= m, m > 0, Q20 radians in [0, pi/4]: n / m through an interpolated
// reciprocal of m's mantissa (a shift-subtract division would cost ~250 cycles on the AVR).
__attribute__((always_inline)) inline uint32_t atan_of_ratio(uint16_t n, uint16_t m) {
    // Both scaled alike so that m fills 16 bits (n <= m keeps up).
    if (!(m & 0xFF00u)) {
        m = static_cast<uint16_t>(m << 8);
        n = static_cast<uint16_t>(n << 8);
    }
    while (!(m & 0x8000u)) {
        m = static_cast<uint16_t>(m << 1);
        n = static_cast<uint16_t>(n << 1);
    }
    // m = x 2^15 with x in [1, 2); 1/x in Q16, so n / m = n recip / 2^31.
    const uint16_t recip = detail::interpolate<false>(kRecipTable, static_cast<uint16_t>(m << 1));
    const uint32_t prod = umul16(n, recip);
    // n / m rounds up to 1 (the reciprocal's chord lies above 1/x).
    if (prod >= 0x80000000UL) return kQuarterPiQ20;
    const uint16_t t =
        static_cast<uint16_t>(static_cast<uint16_t>(prod >> 16) * 2u + (static_cast<uint16_t>(prod) >> 15));  // Q16
    const uint16_t v = detail::interpolate<true>(kAtanTable, t);                                              // Q16
    return umul16(v, 16u);  // Q20 (-Os turns a 32-bit shift by 4 into a loop)
}

}  // namespace

uint32_t mul_q30(uint32_t a, uint32_t b) {
    const uint16_t ah = static_cast<uint16_t>(a >> 16), al = static_cast<uint16_t>(a);
    const uint16_t bh = static_cast<uint16_t>(b >> 16), bl = static_cast<uint16_t>(b);
    // The 64-bit product from four 16 x 16 ones: the middle column (bits 16..31) summed in 32
    // bits takes the carries into the top word without a compare; a 32-bit shift by 16 is free
    // on the AVR (a register choice).
    const uint32_t p1 = umul16(al, bh), p2 = umul16(ah, bl);
    const uint32_t mid = (umul16(al, bl) >> 16) + static_cast<uint16_t>(p1) + static_cast<uint16_t>(p2);
    const uint32_t hi = umul16(ah, bh) + (p1 >> 16) + (p2 >> 16) + (mid >> 16);
    // floor(a b / 2^30) = hi << 2 | bits 30, 31 of the product (the top two of mid's low word).
    return (hi << 2) | static_cast<uint8_t>(static_cast<uint8_t>(static_cast<uint16_t>(mid) >> 8) >> 6);
}

int32_t atan2_q20(int16_t y, int16_t x) {
    uint16_t ax = static_cast<uint16_t>(x), ay = static_cast<uint16_t>(y);
    uint8_t octant = 0;
    if (x < 0) {
        ax = static_cast<uint16_t>(0u - ax);
        octant = 2;
    }
    if (y < 0) {
        ay = static_cast<uint16_t>(0u - ay);
        octant |= 4;
    }
    if (ay > ax) {
        const uint16_t t = ax;
        ax = ay;
        ay = t;
        octant |= 1;
    } else if (ax == 0) {
        return 0;
    }
    int32_t phi = static_cast<int32_t>(atan_of_ratio(ay, ax));  // Q20
    if (octant & 1) phi = kHalfPiQ20 - phi;
    if (octant & 2) phi = kPiQ20 - phi;
    return (octant & 4) ? -phi : phi;
}

namespace detail {
// sqrt(1 + i / 32), i = 0 .. 32, Q15, sagitta-centred: interpolated within 2.9e-5.
const uint16_t kSqrtTable[33] GL_FLASH = {
    32768, 33277, 33777, 34270, 34756, 35236, 35708, 36175, 36636, 37091, 37541,
    37985, 38424, 38858, 39288, 39712, 40133, 40549, 40960, 41368, 41771, 42171,
    42567, 42959, 43348, 43734, 44115, 44494, 44870, 45242, 45611, 45978, 46341,
};
}  // namespace detail

}  // namespace fm
}  // namespace gl
