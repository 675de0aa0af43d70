#include "core/gait_validation.h"

#include "core/fast_math.h"
#include "core/firmware_config.h"
#include "core/foot_path.h"
#include "core/wire_convert.h"

#include <stddef.h>
#include <string.h>

namespace gl {
namespace {

// Out of line: every float compare is a library call on the AVR, inlined ~20 bytes each.
__attribute__((noinline)) bool finite(float v) { return v - v == 0.0f; }
// The negated comparisons reject NaN as well as out-of-range values.
__attribute__((noinline)) bool in_closed(float v, float lo, float hi) { return v >= lo && v <= hi; }
__attribute__((noinline)) bool in_half_open(float v, float lo, float hi) { return v >= lo && v < hi; }
__attribute__((noinline)) bool positive_finite(float v) { return v > 0.0f && finite(v); }

// A verdict from its fields (pass: ok, no parameter, no IK reason). Built in registers: a
// constant ParamCheck literal would be kept in initialised data (RAM) and loaded from there.
ParamCheck verdict(bool ok, uint8_t param, IkStatus ik) {
    ParamCheck c;
    c.ok = ok;
    c.param_index = param;
    c.ik = ik;
    return c;
}
ParamCheck pass() { return verdict(true, kParamNone, IkStatus::ok); }
ParamCheck fail(uint8_t param, IkStatus ik = IkStatus::ok) { return verdict(false, param, ik); }

// IK status of the first unreachable point of one leg's path walking forward, else of the
// first one walking backward (ok when all reachable): the integer foot path the control tick
// plays (foot_target_q) through FiveBarSolverQ::reach (the IK without the angles), forward over the
// whole path first, then backward, which returns what checking both at every point would.
// Walking backward the target is the forward one mirrored about x_offset: foot_target_q's
// x_offset - dx where the forward one is x_offset + dx, i.e. 2 x_offset - forward x, exactly.
// Progress k / kPathSamplesPerSegment in Q16; the stance end s = 1 is the same point as the
// swing start s = 0 (and the swing end the stance start), which the Q16 progress (< 1) reaches
// that way.
IkStatus check_path(FiveBarSolverQ& ik, const FiveBarGeometryQ& leg_geo, const FootPathQ& path, uint8_t leg,
                    uint16_t duty) {
    constexpr uint16_t kStep = 65536u / kPathSamplesPerSegment;
    static_assert((kPathSamplesPerSegment & (kPathSamplesPerSegment - 1)) == 0, "k's low bits are the sample");
    PhaseQ ph;
    // Stance (k < 32): s = 0 .. 1 (s = 1 as the swing start). A leg that is never in stance
    // (psi = 0) only visits the two ends, where its swing starts and stops.
    // Swing (k >= 32): s = 0 (the stance end) always; the interior unless the leg never swings
    // (psi = 1). One loop over both, in that order.
    for (uint8_t backward = 0; backward < 2; ++backward) {
        for (uint8_t k = 0; k < 2 * kPathSamplesPerSegment; ++k) {
            ph.stance = k < kPathSamplesPerSegment;
            const uint8_t j = static_cast<uint8_t>(k & (kPathSamplesPerSegment - 1));
            if (j != 0 && (ph.stance ? duty == 0 : duty >= 10000)) continue;  // a segment never visited
            ph.progress_q16 = static_cast<uint16_t>(j * kStep);
            FootTargetQ t;
            foot_target_q(path, leg, ph, +1, t);
            const int32_t x = backward ? 2 * path.x_offset_q8 - t.x_q8 : t.x_q8;
            const IkStatus st = ik.reach(leg_geo, x, t.y_q8);
            if (st != IkStatus::ok) return st;
        }
    }
    return IkStatus::ok;
}

}  // namespace

ParamCheck validate_gait(const proto::GaitWire& g, const proto::GeometryWire& geo, FiveBarSolverQ& ik) {
    if (g.period_ms < 100 || g.period_ms > 5000) return fail(kParamPeriod);
    // phi_i and psi_i are genes 1 + 2i and 2 + 2i; duty[i] lies 5 fields after phase[i].
    static_assert(offsetof(proto::GaitWire, duty) == offsetof(proto::GaitWire, phase) + 2 * (kBackIndex + 1),
                  "duty[] follows phase[]");
    const uint8_t* p = reinterpret_cast<const uint8_t*>(&g) + offsetof(proto::GaitWire, phase);
    for (uint8_t gene = 1; gene < kParamStride; gene = static_cast<uint8_t>(gene + 2), p += 2) {
        uint16_t phi, psi;
        memcpy(&phi, p, sizeof phi);
        memcpy(&psi, p + sizeof g.phase, sizeof psi);
        if (phi > 9999) return fail(gene);
        if (psi > 10000) return fail(static_cast<uint8_t>(gene + 1));
    }
    if (g.stride_cmm > 6000) return fail(kParamStride);

    // The path of a leg depends only on its duty (through the swing tangent), so legs sharing a
    // duty are checked once.
    FootPathQ path;
    prepare_foot_path_q(geo, g, path);
    const FiveBarGeometryQ leg_geo = leg_geometry(geo);
    for (uint8_t i = 0; i < kLegCount; ++i) {
        uint8_t j = 0;
        while (g.duty[j] != g.duty[i]) ++j;  // the first leg with this duty (j = i at the latest)
        if (j != i) continue;
        const IkStatus st = check_path(ik, leg_geo, path, i, g.duty[i]);
        if (st != IkStatus::ok) return fail(kParamPath, st);
    }
    return pass();
}

ParamCheck validate_gait(const proto::GaitWire& g, const proto::GeometryWire& geo) {
    FiveBarSolverQ ik;
    return validate_gait(g, geo, ik);
}

namespace {
// check_geometry's field ranges, [lo, hi] per GeometryWire field 1..9 in wire order: a loop over
// a flash table instead of nine compare-and-fail sequences. The swing height (6) is bounded by
// the stance height instead (checked before it, so stance - 1 >= 0); the x offset (7) takes any
// value (as uint16_t, the whole range).
constexpr uint8_t kGeometryFirstChecked = 1;  // robot_id (0) takes any value
constexpr uint8_t kGeometryFields = 10;
constexpr uint8_t kSwingField = 6;
// Stored as lo and hi - lo: v in [lo, hi] is v - lo <= hi - lo in 16-bit arithmetic, one compare.
const uint16_t kGeometryRange[2 * (kGeometryFields - kGeometryFirstChecked)] GL_FLASH = {
    1,  0xFFFE,  // 1 axis separation: not zero
    1,  0xFFFE,  // 2 crank
    1,  0xFFFE,  // 3 distal
    0,  4499,    // 4 singularity margin below 45 deg
    1,  0xFFFE,  // 5 stance height: not zero
    0,  0,       // 6 swing height: below the stance height (bound set in the loop)
    0,  0xFFFF,  // 7 x offset: any
    0,  9000,    // 8 back amplitude at most 90 deg
    10, 2990,    // 9 slew limit in [10, 3000] deg/s
};
static_assert(sizeof(proto::GeometryWire) == 2 * kGeometryFields &&
                  offsetof(proto::GeometryWire, swing_height_cmm) == 2 * kSwingField &&
                  offsetof(proto::GeometryWire, singularity_margin_cdeg) == 8 &&
                  offsetof(proto::GeometryWire, max_slew_deg_s) == 18,
              "GeometryWire is ten 16-bit fields in wire order");
}  // namespace

ParamCheck check_geometry(const proto::GeometryWire& g, FiveBarSolverQ& ik) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(&g);
    for (uint8_t i = kGeometryFirstChecked; i < kGeometryFields; ++i) {
        uint16_t v, lo, span;
        memcpy(&v, p + 2 * i, sizeof v);
        flash_read_u16_pair(&kGeometryRange[2 * (i - kGeometryFirstChecked)], lo, span);
        if (i == kSwingField) span = static_cast<uint16_t>(g.stance_height_cmm - 1);  // lo = 0
        if (static_cast<uint16_t>(v - lo) > span) return fail(i);
    }
    const FiveBarGeometryQ leg = leg_geometry(g);
    FootPathQ fp;  // the standing foot and the swing apex in the foot path's own units
    prepare_path_frame_q(g, fp);
    IkStatus st = ik.reach(leg, fp.x_offset_q8, fp.stance_y_q8);
    if (st == IkStatus::ok) st = ik.reach(leg, fp.x_offset_q8, fp.stance_y_q8 + fp.swing_h_q8);
    return st == IkStatus::ok ? pass() : fail(5, st);
}

ParamCheck check_geometry(const proto::GeometryWire& g) {
    FiveBarSolverQ ik;
    return check_geometry(g, ik);
}

uint8_t check_servo_calibration(const proto::ServoCalWire& c) {
    if (c.index >= hal::kServoCount) return 0;
    if (c.min_us < 500 || c.min_us >= c.max_us) return 5;
    if (c.max_us > 2500) return 6;
    if (c.centre_us < c.min_us || c.centre_us > c.max_us) return 1;
    if (static_cast<uint8_t>(static_cast<uint8_t>(c.direction) + 1) & 0xFDu) return 2;  // +1 / -1: 2 / 0
    if (c.scale_dus_per_rad == 0) return 3;
    return kParamNone;
}

ParamCheck validate_gait(const Gait& g, const RobotConfig& cfg) {
    if (!in_closed(g.period_ms, 100.0f, 5000.0f)) return fail(kParamPeriod);
    for (uint8_t i = 0; i <= kBackIndex; ++i) {
        if (!in_half_open(g.phase[i], 0.0f, 1.0f)) return fail(static_cast<uint8_t>(1 + 2 * i));
        if (!in_closed(g.duty[i], 0.0f, 1.0f)) return fail(static_cast<uint8_t>(2 + 2 * i));
    }
    if (!in_closed(g.stride_mm, 0.0f, 60.0f)) return fail(kParamStride);
    // A phase just below 1 rounds to 10000 on the wire, which is phase 0 of the next cycle.
    proto::GaitWire w = gait_to_wire(g);
    for (uint8_t i = 0; i <= kBackIndex; ++i)
        if (w.phase[i] > 9999) w.phase[i] = 0;
    return validate_gait(w, geometry_to_wire(cfg));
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
    FiveBarSolver ik;
    if (ik.ik(leg, path.x_offset_mm, -path.stance_height_mm, front, rear) != IkStatus::ok) return false;
    const float apex_y = path.swing_height_mm - path.stance_height_mm;
    return ik.ik(leg, path.x_offset_mm, apex_y, front, rear) == IkStatus::ok;
}

bool validate_servo_calibration(const ServoCalibration& c) {
    if (c.direction != 1 && c.direction != -1) return false;
    if (!positive_finite(c.us_per_rad)) return false;
    if (!finite(c.zero_angle_rad)) return false;
    if (c.min_us < 500 || c.max_us > 2500 || !(c.min_us < c.max_us)) return false;
    return c.centre_us >= c.min_us && c.centre_us <= c.max_us;
}

}  // namespace gl
