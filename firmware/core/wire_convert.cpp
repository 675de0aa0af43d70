#include "core/wire_convert.h"

#include <math.h>

namespace gl {
namespace {
constexpr float kRadPerCdeg = 3.14159265358979f / 18000.0f;
constexpr float kFraction = 10000.0f;  // phase/duty units: 1/10000 of T
constexpr float kCmm = 100.0f;         // 0.01 mm
// v / 100 (the wire's 0.01 mm and 0.01 deg); out of line: each inline conversion and division
// costs the AVR ~30 bytes of argument moves (the int -> float conversion is exact either way).
__attribute__((noinline)) float hundredths(int32_t v) { return static_cast<float>(v) / 100.0f; }
}  // namespace

uint16_t to_u16(float v, float scale) {
    float s = v * scale;
    if (!(s > 0.0f)) return 0;  // also NaN
    if (s >= 65535.0f) return 65535;
    return static_cast<uint16_t>(s + 0.5f);
}

int16_t to_i16(float v, float scale) {
    float s = v * scale;
    if (s != s) return 0;
    if (s >= 32767.0f) return 32767;
    if (s <= -32768.0f) return -32768;
    return static_cast<int16_t>(s < 0 ? s - 0.5f : s + 0.5f);
}

Gait gait_from_wire(const proto::GaitWire& w) {
    Gait g;
    g.period_ms = w.period_ms;
    for (uint8_t i = 0; i < 5; ++i) {
        g.phase[i] = w.phase[i] / kFraction;
        g.duty[i] = w.duty[i] / kFraction;
    }
    g.stride_mm = hundredths(w.stride_cmm);
    return g;
}

proto::GaitWire gait_to_wire(const Gait& g) {
    proto::GaitWire w;
    w.period_ms = to_u16(g.period_ms, 1.0f);
    for (uint8_t i = 0; i < 5; ++i) {
        w.phase[i] = to_u16(g.phase[i], kFraction);
        w.duty[i] = to_u16(g.duty[i], kFraction);
    }
    w.stride_cmm = to_u16(g.stride_mm, kCmm);
    return w;
}

ServoCalibration servo_cal_from_wire(const proto::ServoCalWire& w) {
    ServoCalibration c;
    c.centre_us = w.centre_us;
    c.direction = w.direction;
    c.us_per_rad = w.scale_dus_per_rad / 10.0f;
    c.zero_angle_rad = w.zero_cdeg * kRadPerCdeg;
    c.min_us = w.min_us;
    c.max_us = w.max_us;
    return c;
}

proto::ServoCalWire servo_cal_to_wire(uint8_t index, const ServoCalibration& c) {
    proto::ServoCalWire w;
    w.index = index;
    w.centre_us = c.centre_us;
    w.direction = c.direction;
    w.scale_dus_per_rad = to_u16(c.us_per_rad, 10.0f);
    w.zero_cdeg = to_i16(c.zero_angle_rad, 1.0f / kRadPerCdeg);
    w.min_us = c.min_us;
    w.max_us = c.max_us;
    return w;
}

static void geometry_from_wire(const proto::GeometryWire& w, FiveBarGeometry& leg, FootPathConfig& path) {
    static_assert(kCmm == 100.0f, "hundredths() is the cmm conversion");
    leg.axis_separation_mm = hundredths(w.axis_separation_cmm);
    leg.crank_mm = hundredths(w.crank_cmm);
    leg.distal_mm = hundredths(w.distal_cmm);
    leg.singularity_margin_deg = hundredths(w.singularity_margin_cdeg);
    path.stance_height_mm = hundredths(w.stance_height_cmm);
    path.swing_height_mm = hundredths(w.swing_height_cmm);
    path.x_offset_mm = hundredths(w.x_offset_cmm);
    path.back_amplitude_deg = hundredths(w.back_amplitude_cdeg);
}

void geometry_from_wire(const proto::GeometryWire& w, RobotConfig& cfg) {
    cfg.robot_id = w.robot_id;
    geometry_from_wire(w, cfg.leg, cfg.path);
    cfg.max_slew_deg_per_s = w.max_slew_deg_s;
}

proto::GeometryWire geometry_to_wire(const RobotConfig& cfg) {
    proto::GeometryWire w;
    w.robot_id = cfg.robot_id;
    w.axis_separation_cmm = to_u16(cfg.leg.axis_separation_mm, kCmm);
    w.crank_cmm = to_u16(cfg.leg.crank_mm, kCmm);
    w.distal_cmm = to_u16(cfg.leg.distal_mm, kCmm);
    w.singularity_margin_cdeg = to_u16(cfg.leg.singularity_margin_deg, 100.0f);
    w.stance_height_cmm = to_u16(cfg.path.stance_height_mm, kCmm);
    w.swing_height_cmm = to_u16(cfg.path.swing_height_mm, kCmm);
    w.x_offset_cmm = to_i16(cfg.path.x_offset_mm, kCmm);
    w.back_amplitude_cdeg = to_u16(cfg.path.back_amplitude_deg, 100.0f);
    w.max_slew_deg_s = to_u16(cfg.max_slew_deg_per_s, 1.0f);
    return w;
}

FirmwareConfig to_firmware_config(const RobotConfig& cfg) {
    FirmwareConfig fw;
    fw.geometry = geometry_to_wire(cfg);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) fw.servo[i] = servo_cal_to_wire(i, cfg.servo[i]);
    return fw;
}

RobotConfig from_firmware_config(const FirmwareConfig& fw) {
    RobotConfig cfg;
    geometry_from_wire(fw.geometry, cfg);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) cfg.servo[i] = servo_cal_from_wire(fw.servo[i]);
    return cfg;
}

}  // namespace gl
