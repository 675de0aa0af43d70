#include "core/five_bar_ik.h"

#include <math.h>

namespace gl {
namespace {

constexpr float kDegToRad = 3.14159265f / 180.0f;

// sin/cos of the singularity margin. Recomputing them each call would cost more than the whole
// IK on the AVR, and the margin changes only when a new robot description arrives.
struct MarginTrig {
    float margin_deg = -1.0f;
    float sin_m = 0.0f;
    float cos_m = 1.0f;
};
MarginTrig g_margin;

const MarginTrig& margin_trig(float margin_deg) {
    if (margin_deg != g_margin.margin_deg) {
        g_margin.margin_deg = margin_deg;
        g_margin.sin_m = sinf(margin_deg * kDegToRad);
        g_margin.cos_m = cosf(margin_deg * kDegToRad);
    }
    return g_margin;
}

inline bool finite(float v) { return v - v == 0.0f; }  // false for NaN and +-inf

// Elbow of the crank on motor (mx, 0) for foot (px, py). side = +1 puts the elbow on the
// counter-clockwise side of the direction motor -> foot (the front knee for a foot below the
// axes), -1 on the clockwise side (the rear knee). dist2 = |P - M|^2, already range-checked.
inline void elbow(float mx, float px, float py, float dist2, float crank, float distal, float side,
                  float& ex, float& ey) {
    const float ux = px - mx;
    const float uy = py;
    // Distance from the motor, along M->P, of the chord through both circle intersections,
    // expressed as a fraction of |M - P| (avoids a division by the distance itself).
    const float a_frac = (crank * crank - distal * distal + dist2) / (2.0f * dist2);
    float h2 = crank * crank / dist2 - a_frac * a_frac;  // (half-chord / |M - P|)^2
    if (h2 < 0.0f) h2 = 0.0f;                             // rounding at the annulus edge
    const float h_frac = side * sqrtf(h2);
    ex = mx + a_frac * ux - h_frac * uy;
    ey = a_frac * uy + h_frac * ux;
}

}  // namespace

IkStatus five_bar_ik(const FiveBarGeometry& g, float x, float y, float& theta_front,
                     float& theta_rear) {
    if (!finite(x) || !finite(y)) return IkStatus::not_finite;
    const float a = g.crank_mm;
    const float b = g.distal_mm;
    const float half_d = 0.5f * g.axis_separation_mm;
    if (!finite(a) || !finite(b) || !finite(half_d) || !finite(g.singularity_margin_deg))
        return IkStatus::not_finite;
    const MarginTrig& m = margin_trig(g.singularity_margin_deg);

    // Annulus shrunk by the margin, by the law of cosines on the elbow angle gamma:
    // |P - M|^2 = a^2 + b^2 - 2ab cos(gamma), gamma in [margin, 180 - margin].
    const float ab2 = a * a + b * b;
    const float spread = 2.0f * a * b * m.cos_m;
    const float min2 = ab2 - spread;
    const float max2 = ab2 + spread;

    const float dxf = x - half_d;
    const float dxr = x + half_d;
    const float y2 = y * y;
    const float df2 = dxf * dxf + y2;
    const float dr2 = dxr * dxr + y2;
    if (!(df2 >= min2 && df2 <= max2)) return IkStatus::out_of_reach_front;
    if (!(dr2 >= min2 && dr2 <= max2)) return IkStatus::out_of_reach_rear;

    float efx, efy, erx, ery;
    elbow(half_d, x, y, df2, a, b, +1.0f, efx, efy);
    elbow(-half_d, x, y, dr2, a, b, -1.0f, erx, ery);

    // Angle between the distal links at the foot: cross(E_f - P, E_r - P) = b^2 sin(angle),
    // positive when the foot hangs below the elbows. Both collinear cases (links folded onto
    // each other or stretched into one line) give sin = 0.
    const float wfx = efx - x, wfy = efy - y;
    const float wrx = erx - x, wry = ery - y;
    const float cross = wfx * wry - wfy * wrx;
    if (!(cross >= b * b * m.sin_m)) return IkStatus::near_singularity;

    theta_front = atan2f(efy, efx - half_d);
    theta_rear = atan2f(ery, erx + half_d);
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
