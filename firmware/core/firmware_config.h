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

// The leg of a geometry record, as the IK takes it (the margin is validated to < 45 deg).
inline FiveBarGeometryQ leg_geometry(const proto::GeometryWire& g) {
    FiveBarGeometryQ leg;
    leg.axis_separation_cmm = g.axis_separation_cmm;
    leg.crank_cmm = g.crank_cmm;
    leg.distal_cmm = g.distal_cmm;
    leg.singularity_margin_cdeg = static_cast<int16_t>(g.singularity_margin_cdeg > 9000 ? 9001 : g.singularity_margin_cdeg);
    return leg;
}

}  // namespace gl
