// SPEC 3 validity: what the firmware accepts. Anything else is rejected with the index of the
// offending gene so the host can say which parameter is wrong.
#pragma once
#include <stdint.h>
#include "core/five_bar_ik.h"
#include "core/types.h"

namespace gl {

// Gene indices of ParamCheck::param_index (the order of SPEC 3's G).
constexpr uint8_t kParamPeriod = 0;        // T
// phi_i = 1 + 2i, psi_i = 2 + 2i for legs i = 0..3; the back: phi_b = 9, psi_b = 10
constexpr uint8_t kParamBackPhase = 9;
constexpr uint8_t kParamBackDuty = 10;
constexpr uint8_t kParamStride = 11;       // L
constexpr uint8_t kParamPath = 12;         // the foot path as a whole (IK unreachable)
constexpr uint8_t kParamNone = 0xFF;       // ok

inline uint8_t param_phase_index(uint8_t leg) { return static_cast<uint8_t>(1 + 2 * leg); }
inline uint8_t param_duty_index(uint8_t leg) { return static_cast<uint8_t>(2 + 2 * leg); }

struct ParamCheck {
    bool ok;
    uint8_t param_index;  // first offending gene (kParamNone when ok)
    IkStatus ik;          // for kParamPath: why the IK refused; ok otherwise
};

// Number of distinct path points checked per leg and direction (stance line and swing arc,
// both switch points included).
constexpr uint8_t kPathSamplesPerSegment = 32;  // 33 stance + 31 inner swing = 64 per cycle

// T in [100, 5000] ms, phi in [0, 1), psi in [0, 1], L in [0, 60] mm, NaN/inf rejected (checked
// in gene order), then every leg's foot path, walking forward and backward, reachable by the IK.
// The path checked is the one the firmware plays: the integer foot_target_q (within 0.01 mm of
// the float foot_target).
// Assumes the robot's geometry passed validate_geometry.
ParamCheck validate_gait(const Gait& g, const RobotConfig& cfg);

// Finite, positive lengths, margin in [0, 45) deg, stance height > 0, swing height in
// [0, stance height), back amplitude in [0, 90] deg, and the standing foot (x_offset,
// -stance_height) and the swing apex reachable.
bool validate_geometry(const FiveBarGeometry& leg, const FootPathConfig& path);

// Finite, direction +-1, 500 <= min < max <= 2500, centre in [min, max], scale > 0.
bool validate_servo_calibration(const ServoCalibration& c);

}  // namespace gl
