#include "core/foot_path.h"

#include <math.h>

#include "core/fast_math.h"

namespace gl {
namespace {
constexpr float kPi = 3.14159265f;
}

float swing_end_tangent_mm(float stride_mm, float duty) {
    // Stance speed in swing-progress units: -L/(psi T) * (1 - psi) T. Compare before dividing so
    // psi = 0 (never in stance) takes the limit instead of dividing by zero.
    const float rest = 1.0f - duty;
    if (rest >= kSwingTangentLimit * duty) return -kSwingTangentLimit * stride_mm;
    return -stride_mm * rest / duty;
}

FootTarget foot_target(const FootPathConfig& cfg, float stride_mm, float duty, PhaseState ph, int8_t direction) {
    const float half = 0.5f * stride_mm;
    const float s = ph.progress;
    float dx;  // relative to x_offset, forward walking
    float y = -cfg.stance_height_mm;
    if (ph.stance) {
        dx = half - stride_mm * s;
    } else {
        // Hermite from -L/2 to +L/2 with both end tangents m:
        // x(s) = -L/2 + L (3s^2 - 2s^3) + m s (1 - s)(1 - 2s).
        const float m = swing_end_tangent_mm(stride_mm, duty);
        const float s2 = s * s;
        dx = -half + stride_mm * (3.0f * s2 - 2.0f * s2 * s) + m * s * (1.0f - s) * (1.0f - 2.0f * s);
        const float lift = sinf(kPi * s);
        y += cfg.swing_height_mm * lift * lift;
    }
    FootTarget t;
    t.x_mm = cfg.x_offset_mm + (direction < 0 ? -dx : dx);
    t.y_mm = y;
    return t;
}

int32_t cmm_to_q8(int32_t cmm) {
    // 2.56 cmm rounded half away from zero as one unsigned division: (256 cmm + 48) / 100 for
    // cmm >= 0, and for cmm < 0 -floor((256 |cmm| + 48) / 100) = floor((256 cmm + 51) / 100),
    // both shifted by 2^20 hundreds to stay positive; |cmm| < 2^18 (the wire's fields are 16-bit).
    // No sign handling around the division (it kept the whole argument across the call).
    constexpr uint32_t kOffset = 100UL << 20;
    const uint32_t n = static_cast<uint32_t>(cmm) * 256 + kOffset + (cmm < 0 ? 51 : 48);
    return static_cast<int32_t>(n / 100) - static_cast<int32_t>(1UL << 20);
}

namespace {
// swing_end_tangent_q8 for the stride already in Q8 (l <= 167772).
int32_t tangent_q8(uint32_t l, uint16_t duty) {
    // As swing_end_tangent_mm: -L (1 - psi) / psi, limited to 2 L (also for psi = 0).
    const uint16_t rest = duty < 10000 ? static_cast<uint16_t>(10000 - duty) : 0;
    // rest >= 2 duty (in 16 bits): the limit; one negation for both.
    const uint32_t m = duty <= (rest >> 1) ? 2 * l : (l * rest + duty / 2) / duty;  // < 2^31
    return -static_cast<int32_t>(m);
}
}  // namespace

int32_t swing_end_tangent_q8(uint16_t stride_cmm, uint16_t duty) {
    return tangent_q8(static_cast<uint32_t>(cmm_to_q8(stride_cmm)), duty);
}

__attribute__((noinline)) void prepare_path_frame_q(const proto::GeometryWire& geo, FootPathQ& out) {
    out.x_offset_q8 = cmm_to_q8(geo.x_offset_cmm);
    out.stance_y_q8 = -cmm_to_q8(geo.stance_height_cmm);
    out.swing_h_q8 = cmm_to_q8(geo.swing_height_cmm);
}

void prepare_foot_path_q(const proto::GeometryWire& geo, const proto::GaitWire& g, FootPathQ& out) {
    prepare_path_frame_q(geo, out);
    out.stride_q8 = cmm_to_q8(g.stride_cmm);
    for (uint8_t i = 0; i < kLegCount; ++i)
        out.tangent_q8[i] = tangent_q8(static_cast<uint32_t>(out.stride_q8), g.duty[i]);
}

namespace {
// (a * b) >> 16 for |a| < 2^24 and 0 <= b <= 65536, without a 64-bit product: b = 65536 gives a
// itself; otherwise a is split into 16-bit halves (a = hi 2^16 + lo, lo unsigned, hi =
// floor(a / 2^16) in [-256, 256)), each half times b.
__attribute__((noinline)) int32_t mul_q16(int32_t a, uint32_t b) {
    if (b > 0xFFFFu) return a;
    const uint16_t b16 = static_cast<uint16_t>(b);
    const int16_t hi = static_cast<int16_t>(a >> 16);  // arithmetic shift: floor
    return static_cast<int32_t>(hi) * static_cast<int32_t>(b16) +
           static_cast<int32_t>(fm::umul16(static_cast<uint16_t>(a), b16) >> 16);
}
}  // namespace

int16_t steer_scale_q8(int8_t pct) {
    // 2.5625 = 41 / 16 on |pct| (symmetric about 0): 100 -> 256, 50 -> 128, 40 -> 102. No division.
    const int16_t m = static_cast<int16_t>(((pct < 0 ? -pct : pct) * 41) >> 4);
    return static_cast<int16_t>(pct < 0 ? -m : m);
}

void foot_target_scaled_q(const FootPathQ& p, uint8_t leg, PhaseQ ph, int16_t scale_q8, FootTargetQ& out) {
    const uint16_t s = ph.progress_q16;
    // dx = L/2 - L f for the stance (f = s); for the swing
    // x(s) = -L/2 + L (3s^2 - 2s^3) + m s (1 - s)(1 - 2s) = m g - (L/2 - L f), f = 3s^2 - 2s^3:
    // one product by L for both. The path's fields are read where they are used (fewer values
    // kept across the calls; out is never part of p).
    out.y_q8 = p.stance_y_q8;
    uint32_t f = s;
    int16_t g = 0;
    if (!ph.stance) {
        out.y_q8 += mul_q16(p.swing_h_q8, sin2_pi_q16(s));  // first: nothing else is live yet
        // All factors in Q16.
        const uint16_t s2 = static_cast<uint16_t>((static_cast<uint32_t>(s) * s) >> 16);  // s < 1: fits
        const uint16_t s3 = static_cast<uint16_t>((static_cast<uint32_t>(s2) * s) >> 16);
        // 3 s^2 - 2 s^3 as s^2 + 2 (s^2 - s^3) (s3 <= s2): shifts and adds, no product by 3.
        f = s2 + 2 * static_cast<uint32_t>(s2 - s3);  // in [0, 65536]
        // s (1 - s) (the 16-bit 1 - s is 0 for s = 0, where the product is 0 anyway), doubled:
        // at most 2^15.
        const uint16_t a2 = static_cast<uint16_t>(
            static_cast<uint16_t>((static_cast<uint32_t>(s) * static_cast<uint16_t>(-s)) >> 16) << 1);
        // (1 - 2s) / 2 = 1/2 - s in Q16, in [-32767, 32767] for s > 0 (s = 0 wraps, times a2 = 0).
        const int16_t c = static_cast<int16_t>(static_cast<uint16_t>(0x8000u - s));
        // g = s (1 - s)(1 - 2s), |g| < 6400: a 16x16 product, its high word.
        g = static_cast<int16_t>((static_cast<int32_t>(a2) * c) >> 16);
    }
    const int32_t L = p.stride_q8;
    int32_t dx = (L >> 1) - mul_q16(L, f);  // L >= 0 (validated): a shift, not a library division
    if (!ph.stance) dx = ((p.tangent_q8[leg] * g) >> 16) - dx;
    // |dx| <= 0.63 L < 2^14 in Q8 (L <= 60 mm): a 16 x 16 product. k = +-256 gives +-dx exactly.
    out.x_q8 = p.x_offset_q8 + ((static_cast<int32_t>(static_cast<int16_t>(dx)) * scale_q8) >> 8);
}

}  // namespace gl
