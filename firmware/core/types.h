// The quantities of docs/spec.md in float units (see each field), as the host (trainer, twin, CLI) and
// the float functions of the core use them. The firmware itself holds the same quantities in the
// protocol's fixed-point wire records (core/firmware_config.h); core/wire_convert.h converts.
#pragma once
#include <stdint.h>
#include "hal.h"

namespace gl {

constexpr uint8_t kLegCount = 4;   // spec §1 leg order: 0 = LH, 1 = LF, 2 = RH, 3 = RF
constexpr uint8_t kBackIndex = 4;  // phase/duty index of the back in Gait
constexpr uint8_t kBackServo = 8;  // servo channel of the back; leg i uses 2i (front motor), 2i+1 (rear)

// spec §3: G = (T, phi_1, psi_1, ..., phi_4, psi_4, phi_b, psi_b, L).
struct Gait {
    float period_ms;  // T, validity [100, 5000]
    float phase[5];   // phi_i as fraction of T, [0, 1); index 4 = back
    float duty[5];    // psi_i as fraction of T, [0, 1]; index 4 = back (0 = flat back)
    float stride_mm;  // L, validity [0, 60]
};

// spec §1: the five-bar leg. Motor frame: x forward, y up, origin midway between the motor axes.
struct FiveBarGeometry {
    float axis_separation_mm;      // distance between the two motor axes (default 35)
    float crank_mm;                // both cranks (default 42)
    float distal_mm;               // both distal links (default 68)
    float singularity_margin_deg;  // reject targets closer than this to a singular configuration
};

// Where the feet go: the stance line and the swing arc in the leg frame.
struct FootPathConfig {
    float stance_height_mm;    // foot y during stance is -stance_height_mm (below the axes)
    float swing_height_mm;     // apex of the swing arc above the stance line
    float x_offset_mm;         // centre of the stride along x
    float back_amplitude_deg;  // peak back bend A_b of the back profile
};

// Per-servo calibration: commanded joint angle (radians, leg frame, from +x counter-clockwise)
// to pulse width. pulse = centre_us + direction * us_per_rad * (angle - zero_angle_rad), then
// clamped into [min_us, max_us]: the hard limits that nothing can exceed.
struct ServoCalibration {
    uint16_t centre_us;    // pulse at zero_angle_rad
    int8_t direction;      // +1 or -1 (mounting)
    float us_per_rad;      // scale (MG90S: ~1000 us per 90 deg => 636.6 us/rad)
    float zero_angle_rad;  // joint angle at centre_us
    uint16_t min_us;       // hard limits, within [500, 2500]
    uint16_t max_us;
};

struct RobotConfig {
    uint16_t robot_id;
    FiveBarGeometry leg;
    FootPathConfig path;
    ServoCalibration servo[hal::kServoCount];
    float max_slew_deg_per_s;  // spec §3: MG90S ~0.1 s / 60 deg => 600 deg/s
};

}  // namespace gl
