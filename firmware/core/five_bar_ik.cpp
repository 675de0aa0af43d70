#include "core/five_bar_ik.h"

#include <math.h>
#include <string.h>

#include "core/fast_math.h"

namespace gl {
namespace {

constexpr float kDegToRad = 3.14159265f / 180.0f;
// Largest |coordinate| (mm, relative to a motor) scaled into an int16: targets are scaled by
// 2^shift so that the reach fits in 30000 (squares and their sums stay below 2^31).
constexpr float kMaxScaled = 30000.0f;
constexpr uint8_t kMaxShift = 20;

// Everything that depends only on the geometry, in the fixed-point frame of the solver
// (lengths Q_shift, squared lengths Q_2shift), recomputed only when the geometry changes (the
// key compare is four float compares). Lengths are rounded to the grid once, so the integer
// identities of the solver hold exactly for the rounded geometry (exact for lengths that are
// multiples of 2^-shift mm, e.g. the default 35/42/68 mm with shift 8).
struct GeometryCache {
    uint32_t key[4] = {0xFFFFFFFFUL, 0, 0, 0};  // bits of crank, distal, separation, margin
    bool usable = false;       // the reach fits the fixed-point frame
    uint8_t shift = 0;
    uint32_t exp_add = 0;      // fm::float_exp_add(shift)
    int16_t crank_q = 0;       // a
    int32_t half_sep_q = 0;    // d/2
    int32_t reach_q = 0;       // floor(sqrt(max2)): larger |coordinate| is out of reach
    uint32_t min2 = 0, max2 = 0;    // shrunk annulus, squared
    int32_t k2 = 0;                 // a^2 - b^2
    uint32_t inner2 = 0, outer2 = 0;  // (a - b)^2, (a + b)^2
    int32_t cross_min = 0;          // b^2 sin(margin)
    uint32_t bound_x_bits = 0, bound_y_bits = 0;  // |x|, |y| (float bits) beyond: front out
};
GeometryCache g_cache;

inline uint32_t float_bits(float v) {
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits;
}

const GeometryCache& geometry_cache(const FiveBarGeometry& g) {
    GeometryCache& c = g_cache;
    // Bitwise key (four 32-bit compares; a float compare is a ~50-cycle call on the AVR).
    const uint32_t key[4] = {float_bits(g.crank_mm), float_bits(g.distal_mm),
                             float_bits(g.axis_separation_mm), float_bits(g.singularity_margin_deg)};
    if (key[0] == c.key[0] && key[1] == c.key[1] && key[2] == c.key[2] && key[3] == c.key[3])
        return c;
    memcpy(c.key, key, sizeof key);
    const float a = g.crank_mm, b = g.distal_mm;
    const float m = g.singularity_margin_deg * kDegToRad;
    // Law of cosines on the elbow angle gamma in [margin, 180 - margin]:
    // |P - M|^2 = a^2 + b^2 - 2ab cos(gamma).
    const float spread = 2.0f * a * b * cosf(m);
    const float max2 = a * a + b * b + spread;
    const float min2 = a * a + b * b - spread;
    const float reach = sqrtf(max2);
    c.usable = false;
    if (!(reach > 0.0f) || !(reach * 1.0f <= kMaxScaled) || !(a > 0.0f) || !(b > 0.0f) ||
        !(a + b <= 2.0f * reach))
        return c;
    uint8_t k = 0;
    float scale = 1.0f;
    while (k < kMaxShift && reach * scale * 2.0f <= kMaxScaled && (a + b) * scale * 2.0f <= kMaxScaled) {
        scale *= 2.0f;
        ++k;
    }
    c.shift = k;
    c.exp_add = fm::float_exp_add(k);
    const int32_t aq = static_cast<int32_t>(a * scale + 0.5f);
    const int32_t bq = static_cast<int32_t>(b * scale + 0.5f);
    c.crank_q = static_cast<int16_t>(aq);
    c.half_sep_q = static_cast<int32_t>(0.5f * g.axis_separation_mm * scale + 0.5f);
    const float s2 = scale * scale;
    c.max2 = static_cast<uint32_t>(max2 * s2);
    c.min2 = static_cast<uint32_t>(min2 * s2 + 0.5f);
    c.reach_q = static_cast<int32_t>(reach * scale);
    c.k2 = aq * aq - bq * bq;
    c.inner2 = static_cast<uint32_t>((aq - bq) * (aq - bq));
    c.outer2 = static_cast<uint32_t>((aq + bq) * (aq + bq));
    c.cross_min = static_cast<int32_t>(static_cast<float>(bq * bq) * sinf(m) + 0.5f);
    c.bound_x_bits = float_bits(reach + 0.5f * g.axis_separation_mm);
    c.bound_y_bits = float_bits(reach);
    c.usable = c.half_sep_q < 0x3FFFFFFFL;
    return c;
}

// NaN and +-inf have an all-ones exponent. A bit test costs a few cycles on the AVR where a
// float subtraction and compare cost ~150.
inline bool finite(float v) { return (float_bits(v) & 0x7F800000UL) != 0x7F800000UL; }

// The elbow of the crank on one motor for the foot at u = P - M (Q_shift, |u|^2 = dist2 already
// range-checked), as a Q30 unit vector from the motor. side = +1 puts the elbow on the
// counter-clockwise side of M -> P (the front knee), -1 on the clockwise side (the rear knee).
// With r the elbow, |r| = a, |u| = d:
//   2 d^2 r = (a^2 - b^2 + d^2) u + side * S * perp(u),  S = 2 d^2 h = sqrt(f1 f2),
//   f1 = d^2 - (a - b)^2, f2 = (a + b)^2 - d^2     (Heron: no cancellation at the edges),
// and only the direction of that vector is needed (its length 2 a d^2 is known).
inline void elbow_unit(const GeometryCache& c, int16_t ux, int16_t uy, uint32_t dist2, int8_t side,
                       int32_t& ex, int32_t& ey) {
    const int32_t along = c.k2 + static_cast<int32_t>(dist2);  // |.| <= 2 a d, Q_2shift
    int32_t across = static_cast<int32_t>(fm::sqrt_of_product(dist2 - c.inner2, c.outer2 - dist2));
    if (side < 0) across = -across;
    // (along u + across perp(u)) / 2^16, |.| = 2 a d^2 / 2^16 < 2^31.
    const int32_t wx = fm::mulhi_s32_s16(along, ux) - fm::mulhi_s32_s16(across, uy);
    const int32_t wy = fm::mulhi_s32_s16(along, uy) + fm::mulhi_s32_s16(across, ux);
    fm::unit_q30(wx, wy, ex, ey);
}

// v >> 14 for |v| < 2^29 with a 16-bit result: avr-gcc loops 14 times for a 32-bit shift; the
// high word times 4 plus the top two bits of the low word cost a few instructions.
inline int16_t shr14(int32_t v) {
    return static_cast<int16_t>(static_cast<int16_t>(v >> 16) * 4 +
                                (static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8) >> 6));
}

// Distal link at the foot, elbow - foot = a e - u, Q_shift (rounded).
inline void distal_vector(const GeometryCache& c, int32_t ex, int32_t ey, int16_t ux, int16_t uy,
                          int16_t& vx, int16_t& vy) {
    // e (Q30) * a (Q_shift) / 2^16 = a e in Q_(shift + 14); rounded to Q_shift.
    vx = static_cast<int16_t>(shr14(fm::mulhi_s32_s16(ex, c.crank_q) + 0x2000L) - ux);
    vy = static_cast<int16_t>(shr14(fm::mulhi_s32_s16(ey, c.crank_q) + 0x2000L) - uy);
}

// The whole solver; with angles = nullptr only the status (everything but the two angle
// extractions: validate_gait checks hundreds of targets).
IkStatus solve(const FiveBarGeometry& g, float x, float y, float* angles) {
    if (!finite(x) || !finite(y) || !finite(g.crank_mm) || !finite(g.distal_mm) ||
        !finite(g.axis_separation_mm) || !finite(g.singularity_margin_deg))
        return IkStatus::not_finite;
    const GeometryCache& c = geometry_cache(g);
    if (!c.usable) return IkStatus::not_finite;
    // Far targets (and everything that would not fit the fixed-point frame) are out of reach of
    // the front motor already: |x - d/2| >= |x| - d/2 > reach, or |y| > reach.
    if ((float_bits(x) & 0x7FFFFFFFUL) > c.bound_x_bits ||
        (float_bits(y) & 0x7FFFFFFFUL) > c.bound_y_bits)
        return IkStatus::out_of_reach_front;
    const int32_t xq = fm::float_to_fixed(x, c.exp_add);
    const int32_t yq = fm::float_to_fixed(y, c.exp_add);

    const int32_t dxf = xq - c.half_sep_q;
    const int32_t dxr = xq + c.half_sep_q;
    if (dxf > c.reach_q || dxf < -c.reach_q || yq > c.reach_q || yq < -c.reach_q)
        return IkStatus::out_of_reach_front;
    const int16_t uy = static_cast<int16_t>(yq);
    const int16_t uxf = static_cast<int16_t>(dxf);
    const uint32_t y2 = static_cast<uint32_t>(fm::smul16(uy, uy));
    const uint32_t df2 = static_cast<uint32_t>(fm::smul16(uxf, uxf)) + y2;
    if (!(df2 >= c.min2 && df2 <= c.max2)) return IkStatus::out_of_reach_front;
    if (dxr > c.reach_q || dxr < -c.reach_q) return IkStatus::out_of_reach_rear;
    const int16_t uxr = static_cast<int16_t>(dxr);
    const uint32_t dr2 = static_cast<uint32_t>(fm::smul16(uxr, uxr)) + y2;
    if (!(dr2 >= c.min2 && dr2 <= c.max2)) return IkStatus::out_of_reach_rear;

    int32_t fx, fy, rx, ry;  // elbows: unit vectors from their motors, Q30
    elbow_unit(c, uxf, uy, df2, +1, fx, fy);
    elbow_unit(c, uxr, uy, dr2, -1, rx, ry);

    // Angle between the distal links at the foot: cross(E_f - P, E_r - P) = b^2 sin(angle),
    // positive when the foot hangs below the elbows. Both collinear cases (links folded onto
    // each other or stretched into one line) give sin = 0.
    int16_t vfx, vfy, vrx, vry;
    distal_vector(c, fx, fy, uxf, uy, vfx, vfy);
    distal_vector(c, rx, ry, uxr, uy, vrx, vry);
    const int32_t cross = fm::smul16(vfx, vry) - fm::smul16(vfy, vrx);
    if (!(cross >= c.cross_min)) return IkStatus::near_singularity;

    if (angles) {
        angles[0] = fm::fixed_to_float<29>(fm::angle_of_unit_q29(fx, fy));
        angles[1] = fm::fixed_to_float<29>(fm::angle_of_unit_q29(rx, ry));
    }
    return IkStatus::ok;
}

}  // namespace

IkStatus five_bar_ik(const FiveBarGeometry& g, float x, float y, float& theta_front,
                     float& theta_rear) {
    float angles[2];
    const IkStatus st = solve(g, x, y, angles);
    if (st == IkStatus::ok) {
        theta_front = angles[0];
        theta_rear = angles[1];
    }
    return st;
}

IkStatus five_bar_reach(const FiveBarGeometry& g, float x, float y) {
    return solve(g, x, y, nullptr);
}

bool five_bar_fk(const FiveBarGeometry& g, float theta_front, float theta_rear, float& x,
                 float& y) {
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
