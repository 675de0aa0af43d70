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
constexpr uint8_t kCrc = 2;
constexpr uint8_t kLargestPiece = proto::kGeometryWireSize;
static_assert(kLargestPiece >= proto::kServoCalWireSize && kLargestPiece >= kHeader, "the geometry is the largest piece");

uint16_t servo_at(uint8_t i) { return static_cast<uint16_t>(kServoAt + i * proto::kServoCalWireSize); }

// The record is written and read piece by piece (header, the wire records, the CRC: at most
// kLargestPiece bytes on the stack at a time): the whole record plus a FirmwareConfig copy would
// need ~300 bytes of a 2 KB MCU's stack, at boot, below the IK's own frames.
class RecordWriter {
public:
    explicit RecordWriter(hal::StorageHandle s) : s_(s) {}
    void put(const uint8_t* b, uint8_t n) {
        crc_ = proto::crc16_ccitt(b, n, crc_);
        ok_ = ok_ && s_.write(addr_, b, n) && read_back_matches(b, n);
        addr_ = static_cast<uint16_t>(addr_ + n);
    }
    uint16_t crc() const { return crc_; }
    bool ok() const { return ok_; }

private:
    // A worn or absent EEPROM must not report success. (A loop: memcmp was the image's only
    // use of the library routine.)
    bool read_back_matches(const uint8_t* b, uint8_t n) {
        uint8_t check[kLargestPiece];
        if (!s_.read(addr_, check, n)) return false;
        for (uint8_t i = 0; i < n; ++i)
            if (check[i] != b[i]) return false;
        return true;
    }
    hal::StorageHandle s_;
    uint16_t addr_ = kCalibrationAddr;
    uint16_t crc_ = 0xFFFF;
    bool ok_ = true;
};

// Servo i of the record, as stored (its index checked).
bool read_servo(hal::StorageHandle s, uint8_t i, proto::ServoCalWire& c) {
    uint8_t b[proto::kServoCalWireSize];
    if (!s.read(servo_at(i), b, sizeof b)) return false;
    proto::from_wire(b, c);
    return c.index == i;
}
}  // namespace

// Out of line: inlined into the command handler, its buffers pushed the handler's frame further
// past the AVR's 63-byte displacement (every access beyond it costs an add and a subtract).
__attribute__((noinline)) bool save_calibration(hal::StorageHandle s, const FirmwareConfig& cfg) {
    RecordWriter out(s);
    uint8_t b[kLargestPiece];
    // The header in the piece buffer, byte by byte: a constant array was kept in initialised
    // data (RAM) and copied from there.
    b[0] = 'G';
    b[1] = 'L';
    b[2] = kCalibrationLayout;
    b[3] = kBody;
    out.put(b, kHeader);
    proto::to_wire(cfg.geometry, b);
    out.put(b, proto::kGeometryWireSize);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        proto::to_wire(cfg.servo[i], b);
        out.put(b, proto::kServoCalWireSize);
    }
    const uint16_t crc = out.crc();
    b[0] = static_cast<uint8_t>(crc);
    b[1] = static_cast<uint8_t>(crc >> 8);
    out.put(b, kCrc);
    return out.ok();
}

LoadResult load_calibration(hal::StorageHandle s, FirmwareConfig& cfg) {
    // First pass, piece by piece (0 the header, 1 the geometry, 2.. the servos, the CRC last):
    // the blank test and the CRC over the whole record, and each record's check without touching
    // cfg. The first failing record is reported only once the record as a whole has passed
    // (blank, then header, then CRC).
    constexpr uint8_t kCrcPiece = 2 + hal::kServoCount;
    uint8_t b[kLargestPiece];
    uint16_t addr = kCalibrationAddr;
    uint16_t crc = 0xFFFF;
    bool blank = true;
    bool header_ok = false;
    LoadResult first = LoadResult::ok;
    proto::GeometryWire g;
    for (uint8_t piece = 0; piece <= kCrcPiece; ++piece) {
        const uint8_t n = piece == 0 ? kHeader
                          : piece == 1 ? proto::kGeometryWireSize
                          : piece == kCrcPiece ? kCrc : proto::kServoCalWireSize;
        if (!s.read(addr, b, n)) return LoadResult::blank;
        addr = static_cast<uint16_t>(addr + n);
        for (uint8_t i = 0; i < n; ++i) blank = blank && b[i] == 0xFF;
        if (piece == kCrcPiece) break;   // b holds the stored CRC
        crc = proto::crc16_ccitt(b, n, crc);
        if (piece == 0) {
            header_ok = b[0] == 'G' && b[1] == 'L' && b[2] == kCalibrationLayout && b[3] == kBody;
        } else if (first == LoadResult::ok) {
            if (piece == 1) {
                proto::from_wire(b, g);
                if (!check_geometry(g).ok) first = LoadResult::invalid;
            } else {
                proto::ServoCalWire c;
                proto::from_wire(b, c);
                if (c.index != piece - 2) first = LoadResult::corrupt;
                else if (check_servo_calibration(c) != kParamNone) first = LoadResult::invalid;
            }
        }
    }
    if (blank) return LoadResult::blank;
    if (!header_ok || crc != static_cast<uint16_t>(b[0] | (b[1] << 8))) return LoadResult::corrupt;
    if (first != LoadResult::ok) return first;
    // Second pass: the record is whole and valid; apply it.
    for (uint8_t i = 0; i < hal::kServoCount; ++i)
        if (!read_servo(s, i, cfg.servo[i])) return LoadResult::corrupt;  // storage failed in between
    cfg.geometry = g;
    return LoadResult::ok;
}

}  // namespace gl
