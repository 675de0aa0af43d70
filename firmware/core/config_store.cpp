#include "core/config_store.h"

#include "core/gait_validation.h"
#include "protocol/crc16.h"
#include "protocol/messages.h"

namespace gl {
namespace {
constexpr uint8_t kHeader = 4;
constexpr uint8_t kBody = proto::kGeometryWireSize + hal::kServoCount * proto::kServoCalWireSize;
}  // namespace

uint16_t bump_boot_counter(hal::StorageHandle s) {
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

namespace {
constexpr uint16_t kGeometryAt = kCalibrationAddr + kHeader;
constexpr uint16_t kServoAt = kGeometryAt + proto::kGeometryWireSize;
constexpr uint16_t kCrcAt = kCalibrationAddr + kHeader + kBody;
constexpr uint8_t kChunk = 16;

// The record is written and read piece by piece (at most kChunk bytes on the stack at a time):
// the whole record plus a FirmwareConfig copy would need ~300 bytes of a 2 KB MCU's stack, at boot,
// below the IK's own frames.
class RecordWriter {
public:
    explicit RecordWriter(hal::StorageHandle s) : s_(s) {}
    void put(const uint8_t* b, uint8_t n) {
        crc_ = proto::crc16_ccitt(b, n, crc_);
        ok_ = ok_ && s_.write(addr_, b, n) && read_back_matches(addr_, b, n);
        addr_ = static_cast<uint16_t>(addr_ + n);
    }
    uint16_t crc() const { return crc_; }
    bool ok() const { return ok_; }

private:
    // A worn or absent EEPROM must not report success.
    bool read_back_matches(uint16_t addr, const uint8_t* b, uint8_t n) {
        uint8_t check[kChunk];
        for (uint8_t done = 0; done < n; done = static_cast<uint8_t>(done + kChunk)) {
            const uint8_t k = static_cast<uint8_t>(n - done < kChunk ? n - done : kChunk);
            if (!s_.read(static_cast<uint16_t>(addr + done), check, k)) return false;
            for (uint8_t i = 0; i < k; ++i)
                if (check[i] != b[done + i]) return false;
        }
        return true;
    }
    hal::StorageHandle s_;
    uint16_t addr_ = kCalibrationAddr;
    uint16_t crc_ = 0xFFFF;
    bool ok_ = true;
};

bool read_geometry(hal::StorageHandle s, proto::GeometryWire& g) {
    uint8_t b[proto::kGeometryWireSize];
    if (!s.read(kGeometryAt, b, sizeof b)) return false;
    proto::Reader r(b, sizeof b);
    return proto::read(r, g);
}

bool read_servo(hal::StorageHandle s, uint8_t i, proto::ServoCalWire& c) {
    uint8_t b[proto::kServoCalWireSize];
    if (!s.read(static_cast<uint16_t>(kServoAt + i * proto::kServoCalWireSize), b, sizeof b)) return false;
    proto::Reader r(b, sizeof b);
    return proto::read(r, c) && c.index == i;
}
}  // namespace

bool save_calibration(hal::StorageHandle s, const FirmwareConfig& cfg) {
    RecordWriter out(s);
    uint8_t b[proto::kGeometryWireSize];  // the largest piece
    const uint8_t head[kHeader] = {'G', 'L', kCalibrationLayout, kBody};
    out.put(head, kHeader);
    {
        proto::Writer w(b, sizeof b);
        proto::write(w, cfg.geometry);
        if (!w.ok()) return false;
        out.put(b, static_cast<uint8_t>(w.size()));
    }
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        proto::Writer w(b, sizeof b);
        proto::write(w, cfg.servo[i]);
        if (!w.ok()) return false;
        out.put(b, static_cast<uint8_t>(w.size()));
    }
    const uint16_t crc = out.crc();
    const uint8_t tail[2] = {static_cast<uint8_t>(crc), static_cast<uint8_t>(crc >> 8)};
    out.put(tail, 2);
    return out.ok();
}

LoadResult load_calibration(hal::StorageHandle s, FirmwareConfig& cfg) {
    // Blank check and CRC over the whole record, a chunk at a time.
    uint8_t b[kChunk];
    uint8_t head[kHeader] = {0, 0, 0, 0};
    bool blank = true;
    uint16_t crc = 0xFFFF;
    for (uint8_t off = 0; off < kHeader + kBody; off = static_cast<uint8_t>(off + kChunk)) {
        const uint8_t n = static_cast<uint8_t>(kHeader + kBody - off < kChunk ? kHeader + kBody - off : kChunk);
        if (!s.read(static_cast<uint16_t>(kCalibrationAddr + off), b, n)) return LoadResult::blank;
        for (uint8_t i = 0; i < n; ++i) blank = blank && b[i] == 0xFF;
        if (off == 0)
            for (uint8_t i = 0; i < kHeader; ++i) head[i] = b[i];
        crc = proto::crc16_ccitt(b, n, crc);
    }
    if (!s.read(kCrcAt, b, 2)) return LoadResult::blank;
    if (blank && b[0] == 0xFF && b[1] == 0xFF) return LoadResult::blank;
    if (head[0] != 'G' || head[1] != 'L' || head[2] != kCalibrationLayout || head[3] != kBody)
        return LoadResult::corrupt;
    if (crc != static_cast<uint16_t>(b[0] | (b[1] << 8))) return LoadResult::corrupt;

    // First pass: decode and validate everything without touching cfg.
    proto::GeometryWire g;
    if (!read_geometry(s, g)) return LoadResult::corrupt;
    if (!check_geometry(g).ok) return LoadResult::invalid;
    proto::ServoCalWire c;
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        if (!read_servo(s, i, c)) return LoadResult::corrupt;
        if (check_servo_calibration(c) != kParamNone) return LoadResult::invalid;
    }
    // Second pass: the record is whole and valid; apply it.
    for (uint8_t i = 0; i < hal::kServoCount; ++i)
        if (!read_servo(s, i, cfg.servo[i])) return LoadResult::corrupt;  // storage failed in between
    cfg.geometry = g;
    return LoadResult::ok;
}

}  // namespace gl
