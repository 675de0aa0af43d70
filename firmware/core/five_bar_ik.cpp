#include "core/five_bar_ik.h"

#include <math.h>
#include <string.h>

#include "core/fast_math.h"
#include "core/firmware_config.h"
#include "protocol/compiler.h"

namespace gl {
namespace {

constexpr float kDegToRad = 3.14159265f / 180.0f;
// Largest |coordinate| (mm, relative to a motor) scaled into an int16: targets are scaled by
// 2^shift so that the reach fits in 30000 (squares and their sums stay below 2^31).
constexpr float kMaxScaled = 30000.0f;
constexpr uint8_t kMaxShift = 20;

// FiveBarConstants: everything that depends only on the geometry, in the fixed-point frame of
// the solver (lengths Q_shift, squared lengths Q_2shift), rebuilt by a solver only when the
// geometry changes (the key is the geometry's bytes). Lengths are rounded to the grid once, so
// the integer identities of the solver hold exactly for the rounded geometry (exact for lengths
// that are multiples of 2^-shift mm, e.g. the default 35/42/68 mm with shift 8).
using SolverCache = FiveBarConstants;

inline uint32_t float_bits(float v) {
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits;
}

// NaN and +-inf have an all-ones exponent. A bit test on the high half costs a few cycles on the
// AVR where a float compare costs ~50.
inline bool finite(float v) { return (static_cast<uint16_t>(float_bits(v) >> 16) & 0x7F80u) != 0x7F80u; }

// (v k + bias) truncated toward zero, for the cache's conversions: |v k + bias| < 2^31 (the reach bounds
// every scaled length). Out of line: each float operation inline is a call plus ~8 bytes of
// argument moves.
__attribute__((noinline)) int32_t scaled(float v, float k, float bias) { return static_cast<int32_t>(v * k + bias); }

}  // namespace

// Out of line: the float maths of a geometry change would otherwise bloat every solve's frame.
__attribute__((noinline)) void FiveBarSolver::rebuild(const FiveBarGeometry& g) {
    SolverCache& c = c_;
    static_assert(sizeof key_ == sizeof g, "the key is the geometry's bytes");
    memcpy(key_, &g, sizeof g);
    c.usable = false;
    for (uint8_t i = 0; i < 4; ++i)  // the four floats' bits, one test
        if ((static_cast<uint16_t>(key_[i] >> 16) & 0x7F80u) == 0x7F80u) return;
    const float a = g.crank_mm, b = g.distal_mm;
    const float m = g.singularity_margin_deg * kDegToRad;
    // Law of cosines on the elbow angle gamma in [margin, 180 - margin]:
    // |P - M|^2 = a^2 + b^2 - 2ab cos(gamma).
    const float spread = 2.0f * a * b * cosf(m);
    const float max2 = a * a + b * b + spread;
    const float min2 = a * a + b * b - spread;
    const float reach = sqrtf(max2);
    // Sign and order tests on the bits (for non-NaN floats the int order is the float order; a
    // NaN reach fails both): float compares are calls, and this is the firmware's largest
    // cold function.
    const int32_t reach_bits = static_cast<int32_t>(float_bits(reach));
    if (!(reach_bits > 0 && reach_bits <= static_cast<int32_t>(float_bits(kMaxScaled))) ||
        !(static_cast<int32_t>(float_bits(a)) > 0) || !(static_cast<int32_t>(float_bits(b)) > 0) ||
        !(a + b <= 2.0f * reach))
        return;
    uint8_t k = 0;
    float scale = 1.0f;
    while (k < kMaxShift && reach * scale * 2.0f <= kMaxScaled && (a + b) * scale * 2.0f <= kMaxScaled) {
        scale *= 2.0f;
        ++k;
    }
    c.shift = k;
    exp_add_ = fm::float_exp_add(k);
    const int32_t aq = scaled(a, scale, 0.5f);
    const int32_t bq = scaled(b, scale, 0.5f);
    c.half_sep_q = scaled(0.5f * g.axis_separation_mm, scale, 0.5f);
    const float s2 = scale * scale;
    c.max2 = static_cast<uint32_t>(scaled(max2, s2, 0.0f));
    c.min2 = static_cast<uint32_t>(scaled(min2, s2, 0.5f));
    c.reach_q = scaled(reach, scale, 0.0f);
    c.k2 = aq * aq - bq * bq;
    c.abs_k2 = static_cast<uint32_t>(c.k2 < 0 ? -c.k2 : c.k2);
    c.inner2 = static_cast<uint32_t>((aq - bq) * (aq - bq));
    c.outer2 = static_cast<uint32_t>((aq + bq) * (aq + bq));
    c.margin_q20 = scaled(m, 1048576.0f, 0.5f);
    c.span_q20 = fm::kPiQ20 - 2 * c.margin_q20;
    c.bound_x = float_bits(reach + 0.5f * g.axis_separation_mm);
    c.bound_y = float_bits(reach);
    c.usable = c.half_sep_q < 0x3FFFFFFFL;
}

namespace {

// The cache key against a geometry's first n bytes: the XORed bytes ORed in a loop without an
// early exit (a float compare is a ~50-cycle call on the AVR, memcmp's call and loop ~130 cycles
// of a solve).
__attribute__((always_inline)) inline bool key_differs(const void* key, const void* g, uint8_t n) {
    const uint8_t* p = static_cast<const uint8_t*>(g);
    const uint8_t* q = static_cast<const uint8_t*>(key);
    uint8_t differ = 0;
    for (uint8_t i = 0; i < n; ++i) differ |= static_cast<uint8_t>(p[i] ^ q[i]);
    return differ != 0;
}

// One motor's side of the solution for the foot at u = P - M (Q_shift, |u|^2 = dist2 already
// range-checked). In the triangle motor M, elbow E, foot P (|ME| = a, |EP| = b, |MP| = d) with
// alpha the angle at M and beta the angle at P:
//   S = sqrt(f1 f2) = 2 a d sin(alpha) = 2 b d sin(beta),
//   f1 = d^2 - (a - b)^2, f2 = (a + b)^2 - d^2 (Heron: no cancellation at the annulus edges),
//   A = a^2 - b^2 + d^2 = 2 a d cos(alpha),
//   B = b^2 - a^2 + d^2 = 2 b d cos(beta).
// The front elbow (counter-clockwise of M -> P) lies at phi + alpha, the rear one at phi - alpha,
// phi the direction of u; the distal link E - P at phi + pi - beta (front), phi - pi + beta (rear).
// S, A, B are returned on one scale that fits int16, for atan2.
struct Triangle {
    int16_t s, a, b;
};

__attribute__((always_inline)) inline Triangle triangle(const SolverCache& c, uint32_t dist2) {
    int8_t se;
    const uint16_t sm = fm::sqrt_of_product(dist2 - c.inner2, c.outer2 - dist2, se);  // S ~ sm 2^se
    // max(|A|, |B|) = d^2 + |a^2 - b^2| (< 2^31 - 2^16 for a usable geometry). Everything is
    // scaled by 2^(k - 16), k the left shift that brings that maximum just below 2^31, so that
    // the int16 values are high words (a 32-bit shift by 16 is free, by a variable count a loop).
    uint16_t top = static_cast<uint16_t>(static_cast<uint16_t>((dist2 + c.abs_k2) >> 16) + 1u);
    int8_t k = 0;
    if (top < 0x40u) {
        top = static_cast<uint16_t>(top << 8);
        k = 8;
    }
    while (top < 0x4000u) {
        top = static_cast<uint16_t>(top << 1);
        ++k;
    }
    if (se + k > 15) k = static_cast<int8_t>(15 - se);  // S 2^(k - 16) must fit too
    int32_t a = c.k2 + static_cast<int32_t>(dist2);
    int32_t b = static_cast<int32_t>(dist2) - c.k2;
    for (int8_t i = k; i > 0; --i) {
        a *= 2;
        b *= 2;
    }
    Triangle t;
    t.a = static_cast<int16_t>((a + 0x8000L) >> 16);  // rounded; cannot overflow (see top)
    t.b = static_cast<int16_t>((b + 0x8000L) >> 16);
    uint16_t sv = sm;
    for (int8_t i = static_cast<int8_t>(15 - k - se); i > 0 && sv; --i) sv >>= 1;
    sv = static_cast<uint16_t>((sv >> 1) + (sv & 1u));  // rounded; 0xFFFF rounds to 2^15
    t.s = static_cast<int16_t>(sv > 0x7FFFu ? 0x7FFFu : sv);
    return t;
}

// |v| <= b for b < 2^31 in one unsigned compare: v + b lands in [0, 2b] exactly then (wrapping
// far above it otherwise).
inline bool within(int32_t v, uint32_t b) { return static_cast<uint32_t>(v) + b <= 2 * b; }

// v^2 as an unsigned product (the signed one costs a correction call more on the AVR).
__attribute__((always_inline)) inline uint32_t square(int16_t v) {
    const uint16_t m = static_cast<uint16_t>(v < 0 ? -v : v);
    return fm::umul16(m, m);
}

// Angle into [-pi, pi] (one turn at most off: sums of two angles within [-pi, pi]).
// Out of line: 32-bit constants inline cost flash at every call site.
__attribute__((noinline)) int32_t wrap_pi(int32_t a) {
    if (a > fm::kPiQ20) return a - fm::kTwoPiQ20;
    if (a < -fm::kPiQ20) return a + fm::kTwoPiQ20;
    return a;
}

// Q20 -> Q16 rad, rounded half away from zero (what angle_rad_to_q16 gives the float angle).
// For v < 0, -((8 - v) >> 4) = ceil((v - 8) / 16) = (v + 7) >> 4 (flooring shift): one shift.
inline int32_t q20_to_q16(int32_t v) {
    if (v < 0) --v;
    return (v + 8) >> 4;
}

// The whole solver on the cache's grid (xq, yq in Q_shift): the motor angles into theta_q20
// (front, rear; Q20, within one turn of [-pi, pi]: wrap_pi them), or with theta_q20 = nullptr
// only the status (everything but the crank angles: validate_gait checks hundreds of targets).
// Inlined into its callers (on the AVR only the integer interface calls it): the call and a
// second prologue/epilogue cost ~150 cycles per solve.
__attribute__((always_inline)) inline IkStatus solve_fixed(const SolverCache& c, int32_t xq, int32_t yq,
                                                           int32_t* theta_q20) {
    const int32_t dxf = xq - c.half_sep_q;
    const int32_t dxr = xq + c.half_sep_q;
    const uint32_t reach = static_cast<uint32_t>(c.reach_q);  // >= 0
    if (!within(dxf, reach) || !within(yq, reach)) return IkStatus::out_of_reach_front;
    const int16_t uy = static_cast<int16_t>(yq);
    const int16_t uxf = static_cast<int16_t>(dxf);
    const uint32_t y2 = square(uy);
    const uint32_t df2 = square(uxf) + y2;
    if (!(df2 >= c.min2 && df2 <= c.max2)) return IkStatus::out_of_reach_front;
    if (!within(dxr, reach)) return IkStatus::out_of_reach_rear;
    const int16_t uxr = static_cast<int16_t>(dxr);
    const uint32_t dr2 = square(uxr) + y2;
    if (!(dr2 >= c.min2 && dr2 <= c.max2)) return IkStatus::out_of_reach_rear;

    // Per motor, one inlined copy for both (a loop, not two expansions: flash): the direction phi
    // of u, its triangle, the angle beta at the foot and, for the angles, alpha at the motor.
    // Signed angle from the front distal link to the rear one at the foot: (phi_r - pi + beta_r)
    // - (phi_f + pi - beta_f) = phi_r - phi_f + beta_f + beta_r, in [-pi, 3 pi] (u_f and u_r
    // share y, so phi_r - phi_f is within [-pi, pi]; each beta in [0, pi]). In (0, pi) the foot
    // hangs below the elbows; 0 or pi are the two collinear cases (folded onto each other or
    // stretched into one line).
    const int32_t phi[2] = {fm::atan2_q20(uy, uxf), fm::atan2_q20(uy, uxr)};
    const uint32_t dist2[2] = {df2, dr2};
    int32_t foot = phi[1] - phi[0] - c.margin_q20;
    for (uint8_t i = 0; i < 2; ++i) {
        const Triangle t = triangle(c, dist2[i]);
        foot += fm::atan2_q20(t.s, t.b);
        if (theta_q20) {
            const int32_t alpha = fm::atan2_q20(t.s, t.a);
            theta_q20[i] = phi[i] + (i == 0 ? alpha : -alpha);  // elbow at phi + alpha (front), phi - alpha (rear)
        }
    }
    // Accepted: sin(foot) >= sin(margin), i.e. foot in [margin, pi - margin] (which wraps around
    // +-pi for a negative margin): foot - margin, taken into [0, 2 pi) (one turn from
    // [-3 pi / 2, 7 pi / 2]), at most pi - 2 margin.
    if (foot < 0) foot += fm::kTwoPiQ20;
    else if (foot >= fm::kTwoPiQ20) foot -= fm::kTwoPiQ20;
    if (foot > c.span_q20) return IkStatus::near_singularity;
    return IkStatus::ok;
}

}  // namespace

// The float interface (the host's): the target onto the grid through the float's exponent.
IkStatus FiveBarSolver::ik(const FiveBarGeometry& g, float x, float y, float& theta_front, float& theta_rear) {
    if (!finite(x) || !finite(y)) return IkStatus::not_finite;
    if (key_differs(key_, &g, sizeof g)) rebuild(g);
    const SolverCache& c = c_;  // unusable for a non-finite geometry too
    if (!c.usable) return IkStatus::not_finite;
    // Far targets (and everything that would not fit the fixed-point frame) are out of reach of
    // the front motor already: |x - d/2| >= |x| - d/2 > reach, or |y| > reach.
    if ((float_bits(x) & 0x7FFFFFFFUL) > c.bound_x || (float_bits(y) & 0x7FFFFFFFUL) > c.bound_y)
        return IkStatus::out_of_reach_front;
    int32_t theta[2];
    const IkStatus st = solve_fixed(c, fm::float_to_fixed(x, exp_add_), fm::float_to_fixed(y, exp_add_), theta);
    if (st == IkStatus::ok) {
        theta_front = fm::fixed_to_float<20>(wrap_pi(theta[0]));
        theta_rear = fm::fixed_to_float<20>(wrap_pi(theta[1]));
    }
    return st;
}

namespace {

// ---- The integer interface (the firmware's) ---------------------------------------------------

// One hundredth of a degree in radians, Q31: round(pi / 18000 * 2^31); |cdeg| <= 9000 keeps the
// product below 2^32.
constexpr uint32_t kRadPerCdegQ31 = 374807UL;

// cos of |cdeg| <= 9000 hundredths of a degree in Q30: Taylor to x^10 in Horner form (error
// below 5e-7 at 90 deg, 1e-10 at the validators' 45 deg).
__attribute__((noinline)) uint32_t cos_cdeg_q30(uint16_t cdeg) {
    const uint32_t x = (static_cast<uint32_t>(cdeg) * kRadPerCdegQ31 + 1) >> 1;  // rad, Q30
    const uint32_t x2 = fm::mul_q30(x, x);
    // 1 - x^2/2 (1 - x^2/12 (1 - x^2/30 (1 - x^2/56 (1 - x^2/90)))), innermost first: t starts at
    // 1 (x^2 t = x^2 exactly), every factor but the last stays in (0, 1], the last saturates at 0.
    static const uint8_t kDivisors[] GL_FLASH = {90, 56, 30, 12, 2};
    uint32_t t = 1UL << 30;
    for (uint8_t i = 0; i < uint8_t{sizeof kDivisors}; ++i) {
        // v <= (pi/2)^2 / 2 < 2^31 (x2 <= (pi/2)^2, t <= 1, divisor >= 2): 1 - v's sign bit tells
        // the saturation.
        const uint32_t v = fm::mul_q30(x2, t) / flash_read_u8(&kDivisors[i]);
        const int32_t r = static_cast<int32_t>((1UL << 30) - v);
        t = r < 0 ? 0 : static_cast<uint32_t>(r);
    }
    return t;
}

// floor(sqrt(v)) by Newton's iteration from 0xFFFF (at least floor(sqrt(v)) for any 32-bit v):
// the iterates fall to floor(sqrt(v)) and stop there: a few library divisions, on the cold
// geometry path.
// The iterate stays 16-bit (it only falls from 0xFFFF); its successor is compared in 32 bits.
__attribute__((noinline)) uint32_t isqrt32(uint32_t v) {
    if (v == 0) return 0;
    uint16_t x = 0xFFFFu;
    for (;;) {
        const uint32_t y = (x + v / x) >> 1;
        if (y >= x) return x;
        x = static_cast<uint16_t>(y);
    }
}

// v 2^k / 100, rounded: cmm onto the grid, below 2^16 for every length FiveBarSolverQ::rebuild converts
// (the grid fits a + b, which bounds d / 2 too, in 30000 steps). Out of line: each variable
// shift is a loop on the AVR.
__attribute__((noinline)) uint16_t to_grid(uint32_t v, uint8_t k) {
    for (uint8_t i = k; i > 0; --i) v <<= 1;
    return static_cast<uint16_t>((v + 50) / 100);
}

// A 16x16 product in plain C: the library's __umulhisi3 (the cold path's five would cost ~30
// bytes each inline).
inline uint32_t product16(uint16_t a, uint16_t b) { return static_cast<uint32_t>(a) * b; }

}  // namespace

// The constants of an integer geometry, in integers only: the same grid and the same quantities
// as FiveBarSolver::rebuild gives the geometry in mm (bit-identical for the default leg, see the
// tests).
// noclone: a copy specialised for the firmware's one solver would store every field with 4-byte
// STS instructions instead of 2-byte displacements from a pointer.
__attribute__((noinline)) GL_NOCLONE void FiveBarSolverQ::rebuild(const FiveBarGeometryQ& g) {
    SolverCache& c = c_;
    static_assert(sizeof g == sizeof key_, "the integer geometry's bytes are the key");
    memcpy(key_, &g, sizeof g);
    c.usable = false;
    const uint16_t a = g.crank_cmm, b = g.distal_cmm, d = g.axis_separation_cmm;
    const int16_t m = g.singularity_margin_cdeg;
    const uint16_t abs_m = static_cast<uint16_t>(m < 0 ? -m : m);
    // Motors further apart than both legs' reach share no reachable foot: refused, which also
    // keeps every scaled length below 2^16.
    if (a == 0 || b == 0 || abs_m > 9000 || d > 2 * (static_cast<uint32_t>(a) + b)) return;
    // The finest grid 2^-k mm on which a + b (>= the reach) still fits 30000 steps.
    // (a + b <= 1500000 >> j is (a + b) 2^j <= 1500000 for integers.)
    uint8_t k = 0;
    for (uint32_t v = static_cast<uint32_t>(a) + b; k < kMaxShift && v <= 1500000UL; v <<= 1) ++k;
    c.shift = k;
    const uint16_t aq = to_grid(a, k);  // cmm -> Q_k mm
    const uint16_t bq = to_grid(b, k);
    // d/2: (d 2^k + 100) / 200 = (d 2^(k-1) + 50) / 100, and k >= 1 (a + b <= 131070 < 1500000).
    c.half_sep_q = to_grid(d, static_cast<uint8_t>(k - 1));
    // Law of cosines on the elbow angle in [margin, 180 - margin] (see FiveBarSolver::rebuild).
    const uint32_t a2 = product16(aq, aq), b2 = product16(bq, bq);
    const uint32_t two_spread = fm::mul_q30(product16(aq, bq) << 2, cos_cdeg_q30(abs_m));  // 2 (2 a b cos m)
    c.max2 = a2 + b2 + (two_spread >> 1);
    c.min2 = a2 + b2 - ((two_spread + 1) >> 1);
    c.reach_q = static_cast<int32_t>(isqrt32(c.max2));
    c.k2 = static_cast<int32_t>(a2 - b2);
    c.abs_k2 = a2 > b2 ? a2 - b2 : b2 - a2;
    const uint16_t diff = aq > bq ? aq - bq : bq - aq;
    c.inner2 = product16(diff, diff);
    c.outer2 = product16(static_cast<uint16_t>(aq + bq), static_cast<uint16_t>(aq + bq));
    const int32_t mq = static_cast<int32_t>((static_cast<uint32_t>(abs_m) * kRadPerCdegQ31 + 1024) >> 11);  // Q20 rad
    c.margin_q20 = m < 0 ? -mq : mq;
    c.span_q20 = fm::kPiQ20 - 2 * c.margin_q20;
    // |x|, |y| in Q8 beyond which the front motor is out of reach (see solve); they also keep the
    // conversion onto a finer grid from overflowing. bx < 2^17 (both terms <= 60000 steps).
    uint32_t bx = static_cast<uint32_t>(c.reach_q + c.half_sep_q) << 8, by = static_cast<uint32_t>(c.reach_q) << 8;
    for (uint8_t i = k; i > 0; --i) {
        bx >>= 1;
        by >>= 1;
    }
    c.bound_x = bx + 1;
    c.bound_y = by + 1;
    c.usable = true;
}

namespace {

// Q8 mm onto the cache's grid 2^-shift mm, |v| within the bounds; rounded half away from zero
// when the grid is coarser (as the float interface's float_to_fixed rounds).
// Coarser: half away from zero with flooring shifts only. For v >= 0 that is
// (v + 2^(d-1)) >> d = ((v >> (d-1)) + 1) >> 1; for v < 0, -((2^(d-1) - v) >> d) =
// ceil((v - 2^(d-1)) / 2^d) = (v - 1 + 2^(d-1)) >> d, the same with v - 1.
__attribute__((noinline)) int32_t q8_to_grid(int32_t v, uint8_t shift) {
    if (shift >= 8) {
        for (uint8_t i = shift; i > 8; --i) v *= 2;
        return v;
    }
    if (v < 0) --v;
    for (uint8_t i = shift; i < 7; ++i) v >>= 1;
    return (v + 1) >> 1;
}

}  // namespace

IkStatus FiveBarSolverQ::solve(const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8, int32_t* front_q16,
                               int32_t* rear_q16) {
    if (key_differs(key_, &g, sizeof g)) rebuild(g);
    const SolverCache& c = c_;
    if (!c.usable) return IkStatus::not_finite;
    // bound_x, bound_y hold Q8 bounds here (see rebuild).
    if (!within(x_q8, c.bound_x) || !within(y_q8, c.bound_y)) return IkStatus::out_of_reach_front;
    int32_t theta[2];
    // The default leg's grid is the foot path's own (shift 8): nothing to convert.
    const bool same = c.shift == 8;
    const IkStatus st = solve_fixed(c, same ? x_q8 : q8_to_grid(x_q8, c.shift), same ? y_q8 : q8_to_grid(y_q8, c.shift),
                                    front_q16 ? theta : nullptr);
    if (st == IkStatus::ok && front_q16) {
        int32_t* const out[2] = {front_q16, rear_q16};
        for (uint8_t i = 0; i < 2; ++i) *out[i] = q20_to_q16(wrap_pi(theta[i]));
    }
    return st;
}

IkStatus five_bar_ik(const FiveBarGeometry& g, float x, float y, float& theta_front, float& theta_rear) {
    FiveBarSolver s;
    return s.ik(g, x, y, theta_front, theta_rear);  // written only once the target is accepted
}

__attribute__((noinline)) FiveBarGeometryQ leg_geometry(const proto::GeometryWire& g) {
    FiveBarGeometryQ leg;
    leg.axis_separation_cmm = g.axis_separation_cmm;
    leg.crank_cmm = g.crank_cmm;
    leg.distal_cmm = g.distal_cmm;
    leg.singularity_margin_cdeg =
        static_cast<int16_t>(g.singularity_margin_cdeg > 9000 ? 9001 : g.singularity_margin_cdeg);
    return leg;
}

IkStatus FiveBarSolverQ::ik(const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8, int32_t& front_q16,
                            int32_t& rear_q16) {
    return solve(g, x_q8, y_q8, &front_q16, &rear_q16);
}

IkStatus FiveBarSolverQ::reach(const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8) {
    return solve(g, x_q8, y_q8, nullptr, nullptr);
}

bool five_bar_fk(const FiveBarGeometry& g, float theta_front, float theta_rear, float& x, float& y) {
    if (!finite(theta_front) || !finite(theta_rear)) return false;
    const float a = g.crank_mm;
    const float b = g.distal_mm;
    const float half_d = 0.5f * g.axis_separation_mm;
    const float efx = half_d + a * cosf(theta_front);
    const float efy = a * sinf(theta_front);
    const float erx = -half_d + a * cosf(theta_rear);
    const float ery = a * sinf(theta_rear);
    // Both distal circles have radius b: the foot is on the perpendicular bisector of the
    // elbows, at h = sqrt(b^2 - (e/2)^2) from their midpoint, clockwise of rear -> front.
    const float vx = efx - erx;
    const float vy = efy - ery;
    const float e2 = vx * vx + vy * vy;
    if (!(e2 > 0.0f) || !finite(e2)) return false;
    const float h2 = b * b / e2 - 0.25f;  // (h / e)^2
    if (!(h2 >= 0.0f)) return false;
    const float h = sqrtf(h2);
    x = 0.5f * (efx + erx) + h * vy;
    y = 0.5f * (efy + ery) - h * vx;
    return true;
}

const char* ik_status_name(IkStatus s) {
    switch (s) {
    case IkStatus::ok: return "ok";
    case IkStatus::not_finite: return "not_finite";
    case IkStatus::out_of_reach_front: return "out_of_reach_front";
    case IkStatus::out_of_reach_rear: return "out_of_reach_rear";
    case IkStatus::near_singularity: return "near_singularity";
    }
    return "unknown";
}

}  // namespace gl
