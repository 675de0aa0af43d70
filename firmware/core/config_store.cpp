#include "core/config_store.h"

#include "core/gait_validation.h"
#include "core/wire_convert.h"
#include "protocol/crc16.h"
#include "protocol/messages.h"

namespace gl {
namespace {
constexpr uint8_t kHeader = 4;
constexpr uint8_t kBody = proto::kGeometryWireSize + hal::kServoCount * proto::kServoCalWireSize;
constexpr uint8_t kRecord = kHeader + kBody + 2;
}  // namespace

uint16_t bump_boot_counter(hal::Storage& s) {
    uint8_t b[4];
    uint16_t n = 0;
    if (s.read(kBootCounterAddr, b, 4)) {
        uint16_t v = static_cast<uint16_t>(b[0] | (b[1] << 8));
        uint16_t inv = static_cast<uint16_t>(b[2] | (b[3] << 8));
        if (static_cast<uint16_t>(v ^ inv) == 0xFFFF) n = v;
    }
    ++n;
    uint16_t inv = static_cast<uint16_t>(~n);
    b[0] = static_cast<uint8_t>(n);
    b[1] = static_cast<uint8_t>(n >> 8);
    b[2] = static_cast<uint8_t>(inv);
    b[3] = static_cast<uint8_t>(inv >> 8);
    s.write(kBootCounterAddr, b, 4);
    return n;
}

bool save_calibration(hal::Storage& s, const RobotConfig& cfg) {
    uint8_t rec[kRecord];
    proto::Writer w(rec, sizeof rec);
    w.u8('G');
    w.u8('L');
    w.u8(kCalibrationLayout);
    w.u8(kBody);
    proto::write(w, geometry_to_wire(cfg));
    for (uint8_t i = 0; i < hal::kServoCount; ++i) proto::write(w, servo_cal_to_wire(i, cfg.servo[i]));
    w.u16(proto::crc16_ccitt(rec, kHeader + kBody));
    if (!w.ok() || w.size() != kRecord) return false;
    if (!s.write(kCalibrationAddr, rec, kRecord)) return false;
    // Read back: a worn or absent EEPROM must not report success.
    uint8_t check[kRecord];
    if (!s.read(kCalibrationAddr, check, kRecord)) return false;
    for (uint8_t i = 0; i < kRecord; ++i)
        if (check[i] != rec[i]) return false;
    return true;
}

LoadResult load_calibration(hal::Storage& s, RobotConfig& cfg) {
    uint8_t rec[kRecord];
    if (!s.read(kCalibrationAddr, rec, kRecord)) return LoadResult::blank;
    bool blank = true;
    for (uint8_t i = 0; i < kRecord; ++i) blank = blank && rec[i] == 0xFF;
    if (blank) return LoadResult::blank;
    if (rec[0] != 'G' || rec[1] != 'L' || rec[2] != kCalibrationLayout || rec[3] != kBody)
        return LoadResult::corrupt;
    uint16_t crc = static_cast<uint16_t>(rec[kHeader + kBody] | (rec[kHeader + kBody + 1] << 8));
    if (crc != proto::crc16_ccitt(rec, kHeader + kBody)) return LoadResult::corrupt;

    RobotConfig loaded = cfg;
    proto::Reader r(rec + kHeader, kBody);
    proto::GeometryWire g;
    if (!proto::read(r, g)) return LoadResult::corrupt;
    geometry_from_wire(g, loaded);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        proto::ServoCalWire c;
        if (!proto::read(r, c) || c.index != i) return LoadResult::corrupt;
        loaded.servo[i] = servo_cal_from_wire(c);
        if (!validate_servo_calibration(loaded.servo[i])) return LoadResult::invalid;
    }
    if (!validate_geometry(loaded.leg, loaded.path)) return LoadResult::invalid;
    cfg = loaded;
    return LoadResult::ok;
}

}  // namespace gl
