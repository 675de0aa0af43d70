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
constexpr uint8_t kCrc = 2;
constexpr uint8_t kLargestPiece = proto::kGeometryWireSize;
static_assert(kLargestPiece >= proto::kServoCalWireSize && kLargestPiece >= kHeader,
              "the geometry is the largest piece");

// Piece k of the record (0 the header, 1 the geometry, 2.. the servos, kCrcPiece the CRC): its
// size. Save and load walk the record in these pieces, at most kLargestPiece bytes on the stack at
// a time (the whole record plus a FirmwareConfig copy would need ~300 bytes of a 2 KB MCU's stack,
// at boot, below the IK's own frames).
constexpr uint8_t kCrcPiece = 2 + hal::kServoCount;
uint8_t piece_size(uint8_t piece) {
    return piece == 0           ? kHeader
           : piece == 1         ? proto::kGeometryWireSize
           : piece == kCrcPiece ? kCrc
                                : proto::kServoCalWireSize;
}
}  // namespace

// Out of line: inlined into the command handler, its buffers pushed the handler's frame further
// past the AVR's 63-byte displacement (every access beyond it costs an add and a subtract).
// One loop over the pieces, each written, read back and compared (a worn or absent EEPROM must
// not report success), the CRC over all but the last.
__attribute__((noinline)) bool save_calibration(hal::StorageHandle s, const FirmwareConfig& cfg) {
    uint8_t b[kLargestPiece];
    uint8_t check[kLargestPiece];
    uint16_t addr = kCalibrationAddr;
    uint16_t crc = 0xFFFF;
    bool ok = true;
    for (uint8_t piece = 0; piece <= kCrcPiece; ++piece) {
        const uint8_t n = piece_size(piece);
        if (piece == 0) {
            // The header byte by byte: a constant array would sit in initialised data (RAM).
            b[0] = 'G';
            b[1] = 'L';
            b[2] = kCalibrationLayout;
            b[3] = kBody;
        } else if (piece == 1) {
            proto::to_wire(cfg.geometry, b);
        } else if (piece != kCrcPiece) {
            proto::to_wire(cfg.servo[piece - 2], b);
        } else {
            b[0] = static_cast<uint8_t>(crc);
            b[1] = static_cast<uint8_t>(crc >> 8);
        }
        crc = proto::crc16_ccitt(b, n, crc);
        // (A loop, not memcmp: that would be the image's only use of the library routine.)
        ok = ok && s.write(addr, b, n) && s.read(addr, check, n);
        if (ok) {
            uint8_t diff = 0;  // the OR of every byte's difference: 0 when all match
            for (uint8_t i = 0; i < n; ++i) diff |= static_cast<uint8_t>(check[i] ^ b[i]);
            ok = diff == 0;
        }
        addr = static_cast<uint16_t>(addr + n);
    }
    return ok;
}

// One pass, piece by piece, straight into cfg: the blank test and the CRC over the whole record,
// and each record's check. The first failing record is reported only once the record as a whole
// has passed (blank, then header, then CRC).
LoadResult load_calibration(hal::StorageHandle s, FirmwareConfig& cfg, FiveBarSolverQ& ik) {
    uint8_t b[kLargestPiece];
    uint16_t addr = kCalibrationAddr;
    uint16_t crc = 0xFFFF;
    uint8_t all = 0xFF;  // the AND of every byte: 0xFF while all are erased cells
    bool header_ok = false;
    LoadResult first = LoadResult::ok;
    for (uint8_t piece = 0; piece <= kCrcPiece; ++piece) {
        const uint8_t n = piece_size(piece);
        if (!s.read(addr, b, n)) return LoadResult::blank;
        addr = static_cast<uint16_t>(addr + n);
        for (uint8_t i = 0; i < n; ++i) all &= b[i];
        if (piece == kCrcPiece) break;  // b holds the stored CRC
        crc = proto::crc16_ccitt(b, n, crc);
        if (piece == 0) {
            header_ok = b[0] == 'G' && b[1] == 'L' && b[2] == kCalibrationLayout && b[3] == kBody;
        } else if (piece == 1) {
            proto::from_wire(b, cfg.geometry);
            if (!check_geometry(cfg.geometry, ik).ok) first = LoadResult::invalid;
        } else {
            const uint8_t i = static_cast<uint8_t>(piece - 2);
            proto::ServoCalWire& c = cfg.servo[i];
            proto::from_wire(b, c);
            if (first != LoadResult::ok) continue;
            if (c.index != i) first = LoadResult::corrupt;
            else if (check_servo_calibration(c) != kParamNone) first = LoadResult::invalid;
        }
    }
    if (all == 0xFF) return LoadResult::blank;
    if (!header_ok || crc != static_cast<uint16_t>(b[0] | (b[1] << 8))) return LoadResult::corrupt;
    return first;
}

}  // namespace gl
