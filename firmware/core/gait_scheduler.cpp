#include "core/gait_scheduler.h"

#include <math.h>

#include "core/fast_math.h"
#include "core/avr_port.h"
#include "protocol/compiler.h"

namespace gl {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kBelowOne = 0.99999994f;  // largest float < 1

// frac(x) in [0, 1) for any finite x. floorf makes it correct for negatives; the final check
// catches x = -tiny, where x - floor(x) = 1 - tiny rounds to exactly 1.
inline float frac01(float x) {
    float f = x - floorf(x);
    if (!(f < 1.0f)) f = 0.0f;
    if (f < 0.0f) f = 0.0f;
    return f;
}

// a / b for 0 <= a < b, kept below 1 against rounding (a/b can round up to 1 when a ~ b).
inline float ratio_below_one(float a, float b) {
    float r = a / b;
    if (!(r < 1.0f)) r = kBelowOne;
    if (r < 0.0f) r = 0.0f;
    return r;
}

}  // namespace

float cycle_phase(float period_ms, float phase_offset, float t_ms) {
    // fmodf is exact, so t/T keeps full precision however large t grows.
    float cyc = fmodf(t_ms, period_ms) / period_ms;  // in (-1, 1)
    return frac01(cyc - phase_offset);
}

PhaseState leg_phase(const Gait& g, uint8_t leg, float t_ms) {
    PhaseState s;
    const float p = cycle_phase(g.period_ms, g.phase[leg], t_ms);
    const float psi = g.duty[leg];
    if (p < psi) {
        s.stance = true;
        s.progress = ratio_below_one(p, psi);
    } else {
        s.stance = false;
        s.progress = ratio_below_one(p - psi, 1.0f - psi);  // psi < 1 here, since p >= psi
    }
    return s;
}

float back_bend_rad(const Gait& g, const FootPathConfig& path, float t_ms) {
    const float psi = g.duty[kBackIndex];
    const float q = cycle_phase(g.period_ms, g.phase[kBackIndex], t_ms);
    if (!(q < psi)) return 0.0f;
    const float sn = sinf(kPi * (q / psi));
    return path.back_amplitude_deg * (kPi / 180.0f) * sn * sn;
}

// ---- Integer form ----------------------------------------------------------------------------

namespace {

// sin^2(pi i / 128), i = 0..32, Q15, after a leading pad entry. The second quarter period is the
// first one mirrored: sin^2(pi/2 - x) = 1 - sin^2(x), which the rounded entries meet exactly
// (entry 64 - i of the whole quarter is 2^15 - entry i), so sin2_pi_q16 reads a pair of this
// half table for either quarter (the pad is the pair's first entry for u = 1/2, where the
// fraction is zero).
const uint16_t kSin2Q15[34] GL_FLASH = {0,    0,     20,    79,    177,   315,   491,   705,   958,   1247, 1573, 1935,
                                        2331, 2761,  3224,  3719,  4244,  4799,  5381,  5990,  6624,  7282, 7961, 8661,
                                        9379, 10114, 10864, 11628, 12403, 13188, 13980, 14778, 15580, 16384};

}  // namespace

// Out of line: prepare_gait_q converts a phase and a duty per leg.
__attribute__((noinline)) uint32_t ten_thousandths_to_q16(uint16_t v) {
    return static_cast<uint32_t>((static_cast<uint32_t>(v) * 65536UL + 5000) / 10000);
}

bool prepare_gait_q(const proto::GaitWire& g, GaitQ& out) {
    if (g.period_ms < 100 || g.period_ms > 5000) return false;
    // Checked whole before out is written (no copy of the prepared gait through the stack).
    for (uint8_t i = 0; i < 5; ++i)
        if (g.phase[i] > 9999 || g.duty[i] > 10000) return false;
    out.period_us = static_cast<uint32_t>(g.period_ms) * 1000UL;
    for (uint8_t i = 0; i < 5; ++i) {
        out.phase_q16[i] = static_cast<uint16_t>(ten_thousandths_to_q16(g.phase[i]));  // 9999 -> 65529
        out.duty_q16[i] = ten_thousandths_to_q16(g.duty[i]);
    }
    return true;
}

uint16_t fraction_q16(uint32_t r, uint32_t d) {
    uint16_t q = 0;
    for (uint8_t i = 0; i < 16; ++i) {
        r <<= 1;
        q = static_cast<uint16_t>(q << 1);
        if (r >= d) {
            r -= d;
            q |= 1u;
        }
    }
    return q;
}

__attribute__((noinline)) uint16_t fraction16_q16(uint16_t r, uint32_t d) {
    if (d > 0xFFFFu) return r;  // d = 65536
    const uint16_t d16 = static_cast<uint16_t>(d);
    uint16_t q = 0;
    for (uint8_t i = 0; i < 16; ++i) {
        // r < d <= 65535, so 2r has 17 bits: with the top bit out, 2r >= d, and the 16-bit
        // difference is the right remainder.
        const bool carry = (r & 0x8000u) != 0;
        r = static_cast<uint16_t>(r << 1);
        q = static_cast<uint16_t>(q << 1);
        if (carry || r >= d16) {
            r = static_cast<uint16_t>(r - d16);
            q |= 1u;
        }
    }
    return q;
}

uint16_t cycle_q16(const GaitQ& q, uint32_t t_us, uint16_t& cycles_done) {
    const uint32_t n = t_us / q.period_us;
    const uint32_t r = t_us % q.period_us;  // one divmod call with the /
    cycles_done = n > 0xFFFFu ? 0xFFFFu : static_cast<uint16_t>(n);
    return fraction_q16(r, q.period_us);
}

// noclone: the copy specialised to the firmware's plan reached the gait by 4-byte absolute
// addresses; through q they are 2-byte displacements.
GL_NOCLONE PhaseQ leg_phase_q(const GaitQ& q, uint8_t i, uint16_t cyc_q16) {
    PhaseQ s;
    const uint16_t p = static_cast<uint16_t>(cyc_q16 - q.phase_q16[i]);
    if (p < q.duty_q16[i]) {
        s.stance = true;
        s.progress_q16 = fraction16_q16(p, q.duty_q16[i]);
    } else {
        s.stance = false;
        s.progress_q16 = fraction16_q16(static_cast<uint16_t>(p - q.duty_q16[i]), 65536UL - q.duty_q16[i]);
    }
    return s;
}

uint32_t sin2_pi_q16(uint16_t u) {
    const uint16_t v = u <= 32768u ? u : static_cast<uint16_t>(-u);  // sin^2(pi s) = sin^2(pi (1 - s))
    const uint8_t k = static_cast<uint8_t>(v >> 9);                  // 0..64
    const uint16_t f = v & 511u;
    // Entries k, k + 1 of the quarter: the half table's pair at k + 1, or for k >= 32 the
    // mirror of its pair at 64 - k (lo = 2^15 - entry k + 1, hi = 2^15 - entry k).
    const bool upper = k >= 32;
    uint16_t lo, hi;
    const uint8_t i = upper ? static_cast<uint8_t>(64 - k) : static_cast<uint8_t>(k + 1);
    flash_read_u16_pair(&kSin2Q15[i], lo, hi);
    const uint16_t half = upper ? static_cast<uint16_t>(0x8000u - hi) : lo;  // entry k, Q15
    // The table rises, so hi - lo >= 0: a 16x16 product (the same step either way).
    return (static_cast<uint32_t>(half) << 1) + ((static_cast<uint32_t>(static_cast<uint16_t>(hi - lo)) * f) >> 8);
}

int32_t back_bend_q16(const GaitQ& q, uint32_t amplitude_q16, uint16_t cyc_q16) {
    const PhaseQ s = leg_phase_q(q, kBackIndex, cyc_q16);
    if (!s.stance) return 0;
    return static_cast<int32_t>(((amplitude_q16 >> 1) * sin2_pi_q16(s.progress_q16)) >> 15);
}

}  // namespace gl
