#include "core/gait_validation.h"

#include "core/fast_math.h"
#include "core/foot_path.h"

namespace gl {
namespace {

// Out of line: every float compare is a library call on the AVR, inlined ~20 bytes each.
__attribute__((noinline)) bool finite(float v) { return v - v == 0.0f; }
// The negated comparisons reject NaN as well as out-of-range values.
__attribute__((noinline)) bool in_closed(float v, float lo, float hi) { return v >= lo && v <= hi; }
__attribute__((noinline)) bool in_half_open(float v, float lo, float hi) { return v >= lo && v < hi; }
__attribute__((noinline)) bool positive_finite(float v) { return v > 0.0f && finite(v); }

ParamCheck pass() { return ParamCheck{true, kParamNone, IkStatus::ok}; }
ParamCheck fail(uint8_t param, IkStatus ik = IkStatus::ok) { return ParamCheck{false, param, ik}; }

// The IK's verdict on a path point walking forward and, mirrored about x_offset, backward:
// the integer foot path the control tick plays (foot_target_q), five_bar_reach (the IK without
// the angles) for the two targets.
IkStatus check_point(const RobotConfig& cfg, const FootPathQ& path, uint8_t leg, PhaseQ ph, IkStatus& backward) {
    const FootTargetQ fwd = foot_target_q(path, leg, ph, +1);
    const float y = fm::fixed_to_float<8>(fwd.y_q8);
    if (backward == IkStatus::ok)
        backward = five_bar_reach(cfg.leg, fm::fixed_to_float<8>(foot_target_q(path, leg, ph, -1).x_q8), y);
    return five_bar_reach(cfg.leg, fm::fixed_to_float<8>(fwd.x_q8), y);
}

// IK status of the first unreachable point of one leg's path walking forward, else of the
// first one walking backward (ok when all reachable). Progress k / kPathSamplesPerSegment in
// Q16; the stance end s = 1 is the same point as the swing start s = 0 (and the swing end the
// stance start), which the Q16 progress (< 1) reaches that way.
IkStatus check_path(const RobotConfig& cfg, const FootPathQ& path, uint8_t leg, float duty) {
    IkStatus backward = IkStatus::ok;
    constexpr uint16_t kStep = 65536u / kPathSamplesPerSegment;
    PhaseQ ph;
    // Stance: s = 0 .. 1 (s = 1 as the swing start below). A leg that is never in stance
    // (psi = 0) only visits the two ends, where its swing starts and stops.
    ph.stance = true;
    const uint8_t stance_n = duty > 0.0f ? kPathSamplesPerSegment : 1;
    for (uint8_t k = 0; k < stance_n; ++k) {
        ph.progress_q16 = static_cast<uint16_t>(k * kStep);
        const IkStatus st = check_point(cfg, path, leg, ph, backward);
        if (st != IkStatus::ok) return st;
    }
    // Swing: s = 0 (the stance end) always; the interior unless the leg never swings (psi = 1).
    ph.stance = false;
    const uint8_t swing_n = duty < 1.0f ? kPathSamplesPerSegment : 1;
    for (uint8_t k = 0; k < swing_n; ++k) {
        ph.progress_q16 = static_cast<uint16_t>(k * kStep);
        const IkStatus st = check_point(cfg, path, leg, ph, backward);
        if (st != IkStatus::ok) return st;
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
    FootPathQ path;
    prepare_foot_path_q(cfg.path, g, path);
    for (uint8_t i = 0; i < kLegCount; ++i) {
        bool seen = false;
        for (uint8_t j = 0; j < i; ++j) seen = seen || g.duty[j] == g.duty[i];
        if (seen) continue;
        const IkStatus st = check_path(cfg, path, i, g.duty[i]);
        if (st != IkStatus::ok) return fail(kParamPath, st);
    }
    return pass();
}

bool validate_geometry(const FiveBarGeometry& leg, const FootPathConfig& path) {
    if (!positive_finite(leg.axis_separation_mm)) return false;
    if (!positive_finite(leg.crank_mm)) return false;
    if (!positive_finite(leg.distal_mm)) return false;
    if (!in_half_open(leg.singularity_margin_deg, 0.0f, 45.0f)) return false;
    if (!positive_finite(path.stance_height_mm)) return false;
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
    if (!positive_finite(c.us_per_rad)) return false;
    if (!finite(c.zero_angle_rad)) return false;
    if (c.min_us < 500 || c.max_us > 2500 || !(c.min_us < c.max_us)) return false;
    return c.centre_us >= c.min_us && c.centre_us <= c.max_us;
}

}  // namespace gl
