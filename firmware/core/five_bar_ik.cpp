#include "core/five_bar_ik.h"

#include <math.h>
#include <string.h>

namespace gl {
namespace {

constexpr float kDegToRad = 3.14159265f / 180.0f;

// Everything that depends only on the geometry: recomputing the margin's cosine each call would
// cost more than the whole IK on the AVR (sinf/cosf ~1700 cycles), and the geometry changes only
// when a new robot description arrives. The key compare is three float compares.
struct GeometryCache {
    float crank = -1.0f, distal = -1.0f, margin_deg = -1.0f;
    float crank2 = 0.0f;       // a^2
    float crank2_m_distal2 = 0.0f;  // a^2 - b^2
    float min2 = 0.0f, max2 = 0.0f; // shrunk annulus, squared
    float cross_min = 0.0f;    // b^2 sin(margin)
};
GeometryCache g_cache;

const GeometryCache& geometry_cache(const FiveBarGeometry& g) {
    GeometryCache& c = g_cache;
    if (g.crank_mm != c.crank || g.distal_mm != c.distal || g.singularity_margin_deg != c.margin_deg) {
        const float a = g.crank_mm, b = g.distal_mm;
        c.crank = a;
        c.distal = b;
        c.margin_deg = g.singularity_margin_deg;
        const float m = g.singularity_margin_deg * kDegToRad;
        // Law of cosines on the elbow angle gamma in [margin, 180 - margin]:
        // |P - M|^2 = a^2 + b^2 - 2ab cos(gamma).
        const float spread = 2.0f * a * b * cosf(m);
        c.crank2 = a * a;
        c.crank2_m_distal2 = a * a - b * b;
        c.min2 = a * a + b * b - spread;
        c.max2 = a * a + b * b + spread;
        c.cross_min = b * b * sinf(m);
    }
    return c;
}

// NaN and +-inf have an all-ones exponent. A bit test costs a few cycles on the AVR where a
// float subtraction and compare cost ~150.
inline bool finite(float v) {
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    return (bits & 0x7F800000UL) != 0x7F800000UL;
}

// Elbow of the crank on a motor, relative to that motor, for the foot at u = P - M with
// dist2 = |u|^2 (already range-checked). side = +1 puts the elbow on the counter-clockwise side
// of M -> P (the front knee for a foot below the axes), -1 on the clockwise side (the rear
// knee). Fractions of |u| avoid taking |u| itself: one division and one square root.
inline void elbow(const GeometryCache& c, float ux, float uy, float dist2, float side, float& rx,
                  float& ry) {
    const float inv = 1.0f / dist2;
    // Distance from the motor to the chord through both circle intersections, / |u|.
    const float a_frac = 0.5f * (c.crank2_m_distal2 + dist2) * inv;
    float h2 = c.crank2 * inv - a_frac * a_frac;  // (half-chord / |u|)^2
    if (h2 < 0.0f) h2 = 0.0f;                      // rounding at the annulus edge
    const float h_frac = side * sqrtf(h2);
    rx = a_frac * ux - h_frac * uy;
    ry = a_frac * uy + h_frac * ux;
}

}  // namespace

IkStatus five_bar_ik(const FiveBarGeometry& g, float x, float y, float& theta_front,
                     float& theta_rear) {
    if (!finite(x) || !finite(y) || !finite(g.crank_mm) || !finite(g.distal_mm) ||
        !finite(g.axis_separation_mm) || !finite(g.singularity_margin_deg))
        return IkStatus::not_finite;
    const GeometryCache& c = geometry_cache(g);
    const float half_d = 0.5f * g.axis_separation_mm;

    const float dxf = x - half_d;
    const float dxr = x + half_d;
    const float y2 = y * y;
    const float df2 = dxf * dxf + y2;
    const float dr2 = dxr * dxr + y2;
    if (!(df2 >= c.min2 && df2 <= c.max2)) return IkStatus::out_of_reach_front;
    if (!(dr2 >= c.min2 && dr2 <= c.max2)) return IkStatus::out_of_reach_rear;

    float fx, fy, rx, ry;  // elbows relative to their motors
    elbow(c, dxf, y, df2, +1.0f, fx, fy);
    elbow(c, dxr, y, dr2, -1.0f, rx, ry);

    // Angle between the distal links at the foot: cross(E_f - P, E_r - P) = b^2 sin(angle),
    // positive when the foot hangs below the elbows. Both collinear cases (links folded onto
    // each other or stretched into one line) give sin = 0. E_f - P = (f - u_f), same for r.
    const float cross = (fx - dxf) * (ry - y) - (fy - y) * (rx - dxr);
    if (!(cross >= c.cross_min)) return IkStatus::near_singularity;

    theta_front = atan2f(fy, fx);
    theta_rear = atan2f(ry, rx);
    return IkStatus::ok;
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
