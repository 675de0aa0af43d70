// Fixed-point wire structs (shared/protocol) <-> the host's float quantities (core/types.h).
// Conversion only: the firmware holds and validates the wire records themselves
// (core/firmware_config.h, gait_validation.h); the host converts its float configuration with
// these before it goes on the wire.
#pragma once
#include "core/firmware_config.h"
#include "core/types.h"
#include "protocol/messages.h"

namespace gl {

Gait gait_from_wire(const proto::GaitWire& w);
proto::GaitWire gait_to_wire(const Gait& g);

ServoCalibration servo_cal_from_wire(const proto::ServoCalWire& w);
proto::ServoCalWire servo_cal_to_wire(uint8_t index, const ServoCalibration& c);

// Geometry, foot path, robot id and slew limit: the RobotConfig fields that are not per servo.
void geometry_from_wire(const proto::GeometryWire& w, RobotConfig& cfg);
proto::GeometryWire geometry_to_wire(const RobotConfig& cfg);

// The whole configuration as the firmware would hold it after the host sent it, and back.
FirmwareConfig to_firmware_config(const RobotConfig& cfg);
RobotConfig from_firmware_config(const FirmwareConfig& fw);

// Fixed-point helpers (round to nearest, saturate into the field's range).
uint16_t to_u16(float v, float scale);
int16_t to_i16(float v, float scale);

}  // namespace gl
