// Servo pulse width -> joint angle: the inverse of the firmware's angle_to_pulse_us for one
// channel's calibration (types.h: pulse = centre + direction * us_per_rad * (angle - zero)).
// This is what the physical servo does with a pulse once it is mounted and calibrated.
#pragma once
#include "core/types.h"

namespace gl::twin {

inline double pulse_to_angle_rad(const ServoCalibration& c, double pulse_us) {
    return c.zero_angle_rad + (pulse_us - c.centre_us) / (c.direction * static_cast<double>(c.us_per_rad));
}

}  // namespace gl::twin
