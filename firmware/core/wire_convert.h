// Fixed-point wire structs (shared/protocol) <-> the core's float quantities.
// Conversion only: range checks happen afterwards on the float values (gait_validation.h), so
// there is one place that decides what is valid and it can name the offending parameter.
#pragma once
#include "core/types.h"
#include "protocol/messages.h"

namespace gl {

Gait gait_from_wire(const proto::GaitWire& w);
proto::GaitWire gait_to_wire(const Gait& g);

ServoCalibration servo_cal_from_wire(const proto::ServoCalWire& w);
proto::ServoCalWire servo_cal_to_wire(uint8_t index, const ServoCalibration& c);

// Geometry, foot path, robot id and slew limit: the RobotConfig fields that are not per servo.
void geometry_from_wire(const proto::GeometryWire& w, RobotConfig& cfg);
// Only the leg geometry and foot path of the wire record: lets a caller validate a new geometry
// without copying a whole RobotConfig (173 bytes of a 2 KB MCU's stack).
void geometry_from_wire(const proto::GeometryWire& w, FiveBarGeometry& leg, FootPathConfig& path);
proto::GeometryWire geometry_to_wire(const RobotConfig& cfg);

// Fixed-point helpers (round to nearest, saturate into the field's range).
uint16_t to_u16(float v, float scale);
int16_t to_i16(float v, float scale);

}  // namespace gl
