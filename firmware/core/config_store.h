// Non-volatile layout: the boot counter and the calibration record (servo calibrations and
// geometry), each protected so that blank or corrupt storage is detected, never trusted.
//
//   addr 0:  boot counter   u16 n, u16 ~n
//   addr 16: calibration    'G' 'L' u8 layout u8 length | GeometryWire | 9 x ServoCalWire | u16 CRC
// Records use the protocol's fixed little-endian wire layout, so the bytes are the same on the
// MCU, in the emulator's EEPROM file and on the host.
#pragma once
#include <stdint.h>
#include "core/hal.h"
#include "core/firmware_config.h"

namespace gl {

constexpr uint16_t kBootCounterAddr = 0;
constexpr uint16_t kCalibrationAddr = 16;
constexpr uint8_t kCalibrationLayout = 1;

// Reads the boot counter (0 if blank/corrupt), increments it, writes it back, returns the new
// value.
uint16_t bump_boot_counter(hal::StorageHandle s);

enum class LoadResult : uint8_t { ok, blank, corrupt, invalid };
// Loads the calibration record into cfg, read and checked in one pass (the geometry through the
// caller's IK solver). On anything but ok, cfg holds whatever part of the record was read: the
// caller puts its defaults in (Firmware::begin).
LoadResult load_calibration(hal::StorageHandle s, FirmwareConfig& cfg, FiveBarSolverQ& ik);
bool save_calibration(hal::StorageHandle s, const FirmwareConfig& cfg);

}  // namespace gl
