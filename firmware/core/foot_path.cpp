#include "core/foot_path.h"

#include <math.h>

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

FootTarget foot_target(const FootPathConfig& cfg, float stride_mm, float duty, PhaseState ph,
                       int8_t direction) {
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

}  // namespace gl
