// Bounds-checked little-endian field writer and reader for frame payloads. Once a write or read
// would pass the end, the object goes into a failed state: ok() turns false and every later call
// does nothing, so a sequence of calls needs only one check at the end.
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

namespace gl {
namespace proto {

class Writer {
public:
    Writer(uint8_t* buf, size_t cap) : buf_(buf), cap_(cap), pos_(0), ok_(true) {}

    void u8(uint8_t v) {
        if (!room(1)) return;
        buf_[pos_++] = v;
    }
    void i8(int8_t v) { u8(static_cast<uint8_t>(v)); }
    void u16(uint16_t v) {
        if (!room(2)) return;
        buf_[pos_++] = static_cast<uint8_t>(v & 0xFF);
        buf_[pos_++] = static_cast<uint8_t>(v >> 8);
    }
    void i16(int16_t v) { u16(static_cast<uint16_t>(v)); }
    void u32(uint32_t v) {
        if (!room(4)) return;
        for (uint8_t k = 0; k < 4; ++k) buf_[pos_++] = static_cast<uint8_t>(v >> (8 * k));
    }
    void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
    void bytes(const uint8_t* p, size_t n) {
        if (!room(n)) return;
        if (n != 0) memcpy(buf_ + pos_, p, n);
        pos_ += n;
    }

    // Marks the payload as invalid (e.g. a length field out of range) so ok() turns false.
    void fail() { ok_ = false; }

    bool ok() const { return ok_; }
    size_t size() const { return pos_; }

private:
    bool room(size_t n) {
        if (!ok_ || n > cap_ - pos_) {
            ok_ = false;
            return false;
        }
        return true;
    }
    uint8_t* buf_;
    size_t cap_;
    size_t pos_;
    bool ok_;
};

class Reader {
public:
    Reader(const uint8_t* buf, size_t n) : buf_(buf), n_(n), pos_(0), ok_(true) {}

    bool u8(uint8_t& v) {
        if (!have(1)) return false;
        v = buf_[pos_++];
        return true;
    }
    bool i8(int8_t& v) {
        uint8_t u = 0;
        if (!u8(u)) return false;
        v = static_cast<int8_t>(u);
        return true;
    }
    bool u16(uint16_t& v) {
        if (!have(2)) return false;
        v = static_cast<uint16_t>(buf_[pos_] | (buf_[pos_ + 1] << 8));
        pos_ += 2;
        return true;
    }
    bool i16(int16_t& v) {
        uint16_t u = 0;
        if (!u16(u)) return false;
        v = static_cast<int16_t>(u);
        return true;
    }
    bool u32(uint32_t& v) {
        if (!have(4)) return false;
        uint32_t r = 0;
        for (uint8_t k = 0; k < 4; ++k) r |= static_cast<uint32_t>(buf_[pos_ + k]) << (8 * k);
        pos_ += 4;
        v = r;
        return true;
    }
    bool i32(int32_t& v) {
        uint32_t u = 0;
        if (!u32(u)) return false;
        v = static_cast<int32_t>(u);
        return true;
    }
    bool bytes(uint8_t* p, size_t n) {
        if (!have(n)) return false;
        if (n != 0) memcpy(p, buf_ + pos_, n);
        pos_ += n;
        return true;
    }

    bool ok() const { return ok_; }
    bool at_end() const { return pos_ == n_; }
    size_t remaining() const { return n_ - pos_; }

private:
    bool have(size_t n) {
        if (!ok_ || n > n_ - pos_) {
            ok_ = false;
            return false;
        }
        return true;
    }
    const uint8_t* buf_;
    size_t n_;
    size_t pos_;
    bool ok_;
};

}  // namespace proto
}  // namespace gl
