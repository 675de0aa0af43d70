#include "core/wire_convert.h"

#include <math.h>

namespace gl {
namespace {
constexpr float kRadPerCdeg = 3.14159265358979f / 18000.0f;
constexpr float kFraction = 10000.0f;  // phase/duty units: 1/10000 of T
constexpr float kCmm = 100.0f;         // 0.01 mm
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
    g.stride_mm = w.stride_cmm / kCmm;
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

void geometry_from_wire(const proto::GeometryWire& w, FiveBarGeometry& leg, FootPathConfig& path) {
    leg.axis_separation_mm = w.axis_separation_cmm / kCmm;
    leg.crank_mm = w.crank_cmm / kCmm;
    leg.distal_mm = w.distal_cmm / kCmm;
    leg.singularity_margin_deg = w.singularity_margin_cdeg / 100.0f;
    path.stance_height_mm = w.stance_height_cmm / kCmm;
    path.swing_height_mm = w.swing_height_cmm / kCmm;
    path.x_offset_mm = w.x_offset_cmm / kCmm;
    path.back_amplitude_deg = w.back_amplitude_cdeg / 100.0f;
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

}  // namespace gl
