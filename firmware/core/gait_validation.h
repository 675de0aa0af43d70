// spec §3 validity: what the firmware accepts. Anything else is rejected with the index of the
// offending gene so the host can say which parameter is wrong.
#pragma once
#include <stdint.h>
#include "core/five_bar_ik.h"
#include "core/types.h"
#include "protocol/messages.h"

namespace gl {

// Gene indices of ParamCheck::param_index (the order of spec §3's G).
constexpr uint8_t kParamPeriod = 0;  // T
// phi_i = 1 + 2i, psi_i = 2 + 2i for legs i = 0..3; the back: phi_b = 9, psi_b = 10
constexpr uint8_t kParamBackPhase = 9;
constexpr uint8_t kParamBackDuty = 10;
constexpr uint8_t kParamStride = 11;  // L
constexpr uint8_t kParamPath = 12;    // the foot path as a whole (IK unreachable)
constexpr uint8_t kParamNone = 0xFF;  // ok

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

// ---- The firmware's checks, on the wire records (integers only) ------------------------------
// SET_GAIT: T in [100, 5000] ms, phi in [0, 9999], psi in [0, 10000] (1/10000), L in [0, 6000]
// (0.01 mm), checked in gene order, then every leg's foot path, walking forward and backward,
// reachable by the IK. The path checked is the one the firmware plays: the integer foot_target_q
// (within 0.01 mm of the float foot_target) through the integer IK.
// Assumes the geometry passed check_geometry. Solves with the caller's solver (the firmware's
// own); the overload without one builds its own for the call (the host's).
ParamCheck validate_gait(const proto::GaitWire& g, const proto::GeometryWire& geo, FiveBarSolverQ& ik);
ParamCheck validate_gait(const proto::GaitWire& g, const proto::GeometryWire& geo);

// SET_GEOMETRY and the EEPROM record: param_index = the first offending GeometryWire field
// (1 axis separation, 2 crank, 3 distal: zero; 4 margin >= 45 deg; 5 stance height zero;
// 6 swing height >= stance height; 8 back amplitude > 90 deg; 9 slew limit outside
// [10, 3000] deg/s), or 5 with ik != ok when the standing foot (x_offset, -stance_height) or the
// swing apex is unreachable. Solvers as for validate_gait.
ParamCheck check_geometry(const proto::GeometryWire& g, FiveBarSolverQ& ik);
ParamCheck check_geometry(const proto::GeometryWire& g);

// SET_SERVO_CAL and the EEPROM record: the first offending ServoCalWire field (0 index >= 9,
// 5 min < 500 or min >= max, 6 max > 2500, 1 centre outside [min, max], 2 direction not +-1,
// 3 scale 0), kParamNone when valid.
uint8_t check_servo_calibration(const proto::ServoCalWire& c);

// ---- The host's checks, on the float quantities -------------------------------------------
// T in [100, 5000] ms, phi in [0, 1), psi in [0, 1], L in [0, 60] mm, NaN/inf rejected (checked
// in gene order), then the firmware's validate_gait on the gait and geometry as they go on the
// wire (core/wire_convert.h): what the robot will answer to SET_GAIT.
ParamCheck validate_gait(const Gait& g, const RobotConfig& cfg);

// Finite, positive lengths, margin in [0, 45) deg, stance height > 0, swing height in
// [0, stance height), back amplitude in [0, 90] deg, and the standing foot (x_offset,
// -stance_height) and the swing apex reachable.
bool validate_geometry(const FiveBarGeometry& leg, const FootPathConfig& path);

// Finite, direction +-1, 500 <= min < max <= 2500, centre in [min, max], scale > 0.
bool validate_servo_calibration(const ServoCalibration& c);

}  // namespace gl
