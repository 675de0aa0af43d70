#include "core/gait_validation.h"

#include "core/foot_path.h"

namespace gl {
namespace {

inline bool finite(float v) { return v - v == 0.0f; }
// The negated comparisons reject NaN as well as out-of-range values.
inline bool in_closed(float v, float lo, float hi) { return v >= lo && v <= hi; }
inline bool in_half_open(float v, float lo, float hi) { return v >= lo && v < hi; }

ParamCheck pass() { return ParamCheck{true, kParamNone, IkStatus::ok}; }
ParamCheck fail(uint8_t param, IkStatus ik = IkStatus::ok) { return ParamCheck{false, param, ik}; }

// The IK's verdict on a path point walking forward and, mirrored about x_offset, backward
// (foot_target with direction -1 is x_offset - dx): one foot_target per point for both
// directions, five_bar_reach (the IK without the angles) for the two targets.
IkStatus check_point(const RobotConfig& cfg, float stride, float duty, PhaseState ph,
                     IkStatus& backward) {
    const FootTarget t = foot_target(cfg.path, stride, duty, ph, +1);
    if (backward == IkStatus::ok) {
        const float mirrored = cfg.path.x_offset_mm - (t.x_mm - cfg.path.x_offset_mm);
        backward = five_bar_reach(cfg.leg, mirrored, t.y_mm);
    }
    return five_bar_reach(cfg.leg, t.x_mm, t.y_mm);
}

// IK status of the first unreachable point of one leg's path walking forward, else of the
// first one walking backward (ok when all reachable).
IkStatus check_path(const RobotConfig& cfg, float stride, float duty) {
    IkStatus backward = IkStatus::ok;
    PhaseState ph;
    // Stance: s = 0 .. 1 inclusive (both switch points). A leg that is never in stance
    // (psi = 0) only visits the two ends, where its swing starts and stops.
    ph.stance = true;
    const uint8_t stance_step = duty > 0.0f ? 1 : kPathSamplesPerSegment;
    for (uint8_t k = 0; k <= kPathSamplesPerSegment; k = static_cast<uint8_t>(k + stance_step)) {
        ph.progress = static_cast<float>(k) / kPathSamplesPerSegment;
        const IkStatus st = check_point(cfg, stride, duty, ph, backward);
        if (st != IkStatus::ok) return st;
    }
    // Swing interior: its ends coincide with the stance ends checked above. A leg always in
    // stance (psi = 1) never swings.
    if (duty < 1.0f) {
        ph.stance = false;
        for (uint8_t k = 1; k < kPathSamplesPerSegment; ++k) {
            ph.progress = static_cast<float>(k) / kPathSamplesPerSegment;
            const IkStatus st = check_point(cfg, stride, duty, ph, backward);
            if (st != IkStatus::ok) return st;
        }
    }
    return backward;
}

}  // namespace

ParamCheck validate_gait(const Gait& g, const RobotConfig& cfg) {
    if (!in_closed(g.period_ms, 100.0f, 5000.0f)) return fail(kParamPeriod);
    for (uint8_t i = 0; i <= kBackIndex; ++i) {
        if (!in_half_open(g.phase[i], 0.0f, 1.0f)) return fail(static_cast<uint8_t>(1 + 2 * i));
        if (!in_closed(g.duty[i], 0.0f, 1.0f)) return fail(static_cast<uint8_t>(2 + 2 * i));
    }
    if (!in_closed(g.stride_mm, 0.0f, 60.0f)) return fail(kParamStride);

    // The path of a leg depends only on its duty (through the swing tangent), so legs sharing a
    // duty are checked once.
    for (uint8_t i = 0; i < kLegCount; ++i) {
        bool seen = false;
        for (uint8_t j = 0; j < i; ++j) seen = seen || g.duty[j] == g.duty[i];
        if (seen) continue;
        const IkStatus st = check_path(cfg, g.stride_mm, g.duty[i]);
        if (st != IkStatus::ok) return fail(kParamPath, st);
    }
    return pass();
}

bool validate_geometry(const FiveBarGeometry& leg, const FootPathConfig& path) {
    if (!(leg.axis_separation_mm > 0.0f) || !finite(leg.axis_separation_mm)) return false;
    if (!(leg.crank_mm > 0.0f) || !finite(leg.crank_mm)) return false;
    if (!(leg.distal_mm > 0.0f) || !finite(leg.distal_mm)) return false;
    if (!in_half_open(leg.singularity_margin_deg, 0.0f, 45.0f)) return false;
    if (!(path.stance_height_mm > 0.0f) || !finite(path.stance_height_mm)) return false;
    if (!in_half_open(path.swing_height_mm, 0.0f, path.stance_height_mm)) return false;
    if (!finite(path.x_offset_mm)) return false;
    if (!in_closed(path.back_amplitude_deg, 0.0f, 90.0f)) return false;
    float front, rear;
    if (five_bar_ik(leg, path.x_offset_mm, -path.stance_height_mm, front, rear) != IkStatus::ok)
        return false;
    const float apex_y = path.swing_height_mm - path.stance_height_mm;
    return five_bar_ik(leg, path.x_offset_mm, apex_y, front, rear) == IkStatus::ok;
}

bool validate_servo_calibration(const ServoCalibration& c) {
    if (c.direction != 1 && c.direction != -1) return false;
    if (!(c.us_per_rad > 0.0f) || !finite(c.us_per_rad)) return false;
    if (!finite(c.zero_angle_rad)) return false;
    if (c.min_us < 500 || c.max_us > 2500 || !(c.min_us < c.max_us)) return false;
    return c.centre_us >= c.min_us && c.centre_us <= c.max_us;
}

}  // namespace gl
