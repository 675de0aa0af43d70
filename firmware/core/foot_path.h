// Where each foot goes over a gait cycle (spec §3), in the leg frame (x forward, y up, mm).
#pragma once
#include <stdint.h>
#include "core/gait_scheduler.h"
#include "core/types.h"

namespace gl {

struct FootTarget {
    float x_mm;
    float y_mm;
};

// Largest |dx/ds| of the swing at lift-off and touch-down, in stride lengths per unit of swing
// progress. Exact velocity matching needs L (1 - psi)/psi, which explodes for short duties
// (psi < 1/3 here) and would throw the foot far outside the stride; capped at 2 L, the swing
// overshoots the stride ends by at most 0.1212 L (7.3 mm at L = 60 mm). The firmware's slew
// limiter absorbs the remaining velocity jump, and the validator samples the overshoot too.
constexpr float kSwingTangentLimit = 2.0f;

// Foot target for a leg in phase ph with duty psi and stride L (direction +1 forward, -1
// backward).
// - Stance: straight line y = -stance_height from x_offset + L/2 to x_offset - L/2 at constant
//   speed (walking forward, the foot moves backward relative to the body).
// - Swing, progress s: y = -stance_height + swing_height sin^2(pi s) (no vertical velocity at
//   lift-off or touch-down); x is the cubic Hermite from x_offset - L/2 to x_offset + L/2 whose
//   end tangents equal the stance velocity expressed in swing-progress units,
//   -L (1 - psi)/psi, limited to kSwingTangentLimit * L: the horizontal velocity is continuous
//   at both switches for psi >= 1/3.
// - direction -1 mirrors x about x_offset (walking backward).
FootTarget foot_target(const FootPathConfig& cfg, float stride_mm, float duty, PhaseState ph, int8_t direction);

// The swing's end tangent dx/ds used by foot_target (negative for forward walking, mm per unit
// swing progress), exposed so tests and the validator can reason about the overshoot.
float swing_end_tangent_mm(float stride_mm, float duty);

// ---- Integer form for the control tick --------------------------------------------------------
// Lengths in Q8 mm (1/256 mm), progress in Q16. Prepared once from the wire records (geometry
// and gait); within 0.01 mm of foot_target for the same genes (stride/heights up to 100 mm).
struct FootPathQ {
    int32_t x_offset_q8;
    int32_t stance_y_q8;  // -stance_height
    int32_t swing_h_q8;
    int32_t stride_q8;              // L
    int32_t tangent_q8[kLegCount];  // swing_end_tangent_mm(L, psi_i) per leg
};
struct FootTargetQ {
    int32_t x_q8;
    int32_t y_q8;
};
// The wire's 0.01 mm -> Q8 mm, rounded half away from zero (|cmm| < 2^18: any 16-bit wire field).
int32_t cmm_to_q8(int32_t cmm);
// swing_end_tangent_mm in Q8 for the wire's stride (0.01 mm) and duty (1/10000).
int32_t swing_end_tangent_q8(uint16_t stride_cmm, uint16_t duty);
void prepare_foot_path_q(const proto::GeometryWire& geo, const proto::GaitWire& g, FootPathQ& out);
// The part of prepare_foot_path_q that depends on the geometry alone: x_offset_q8, stance_y_q8
// and swing_h_q8 (the other fields untouched).
void prepare_path_frame_q(const proto::GeometryWire& geo, FootPathQ& out);
// Steering (spec §3's foot path with a stride scale per side): the horizontal excursion from
// x_offset multiplied by a signed factor k in Q8 (256 = the path as it is, -256 = mirrored, that
// is walking backward; 128 = half the step length). It folds START_TRIAL's direction and the
// side's steering percentage into one number: k = direction x pct x 256 / 100. y is not scaled,
// nor is the back. |k| <= 256 keeps every target between x_offset and the unscaled target at the
// same height.
constexpr int16_t kScaleForwardQ8 = 256;
// pct x 2.56 for pct in -100..100, as floor(|pct| x 41 / 16) with pct's sign (within one unit
// of Q8): +-100 give +-256 exactly, so the unsteered path is foot_target_q's to the bit.
int16_t steer_scale_q8(int8_t pct);
// The firmware's form writes the target through out: an 8-byte struct returned in registers
// goes through the stack on both sides on the AVR.
void foot_target_scaled_q(const FootPathQ& p, uint8_t leg, PhaseQ ph, int16_t scale_q8, FootTargetQ& out);
inline void foot_target_q(const FootPathQ& p, uint8_t leg, PhaseQ ph, int8_t direction, FootTargetQ& out) {
    foot_target_scaled_q(p, leg, ph, direction < 0 ? -kScaleForwardQ8 : kScaleForwardQ8, out);
}
inline FootTargetQ foot_target_q(const FootPathQ& p, uint8_t leg, PhaseQ ph, int8_t direction) {
    FootTargetQ t;
    foot_target_q(p, leg, ph, direction, t);
    return t;
}

}  // namespace gl
