// The robot's configuration as the firmware holds it: the protocol's wire records themselves
// (integer units, shared/protocol/messages.h). The link, the EEPROM record and the control tick
// share this one representation, so nothing on the MCU converts through float (the ATmega328P
// has no FPU; soft-float code alone would fill a tenth of the flash budget). The host's float
// RobotConfig (core/types.h) converts to and from it in core/wire_convert.h.
#pragma once
#include <stdint.h>

#include "core/five_bar_ik.h"
#include "core/hal.h"
#include "protocol/messages.h"

namespace gl {

struct FirmwareConfig {
    proto::GeometryWire geometry;                 // robot id, leg, foot path, slew limit
    proto::ServoCalWire servo[hal::kServoCount];  // servo[i].index == i
};

// The leg of a geometry record, as the IK takes it (the margin is validated to < 45 deg; one
// beyond 90 deg becomes 90.01 deg, which the IK refuses). In five_bar_ik.cpp, out of line: the
// firmware takes it in five places.
FiveBarGeometryQ leg_geometry(const proto::GeometryWire& g);

}  // namespace gl
