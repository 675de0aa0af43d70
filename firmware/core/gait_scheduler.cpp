#include "core/gait_scheduler.h"

#include <math.h>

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

}  // namespace gl
