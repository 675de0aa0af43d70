#include "flash/intel_hex.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <string_view>

namespace gl::flash {

namespace {

std::string hex2(unsigned v) {
    char b[8];
    std::snprintf(b, sizeof b, "0x%02X", v & 0xFFu);
    return b;
}

std::string hex_addr(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%04X", v);
    return b;
}

int nibble(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

const char* type_name(unsigned t) {
    switch (t) {
    case 0x01: return "end-of-file";
    case 0x02: return "extended segment address";
    case 0x03: return "start segment address";
    case 0x04: return "extended linear address";
    case 0x05: return "start linear address";
    default: return "data";
    }
}

}  // namespace

size_t HexImage::data_bytes() const {
    size_t n = 0;
    for (const HexChunk& c : chunks) n += c.bytes.size();
    return n;
}

uint32_t HexImage::end() const {
    uint32_t e = 0;
    for (const HexChunk& c : chunks) e = std::max<uint32_t>(e, c.address + uint32_t(c.bytes.size()));
    return e;
}

std::vector<uint8_t> HexImage::flat(uint32_t size, uint8_t fill) const {
    if (end() > size)
        throw HexError("image reaches byte " + std::to_string(end()) + ", past the " + std::to_string(size) +
                       " bytes it must fit in");
    std::vector<uint8_t> out(size, fill);
    for (const HexChunk& c : chunks) std::copy(c.bytes.begin(), c.bytes.end(), out.begin() + c.address);
    return out;
}

HexImage parse_intel_hex(std::istream& in, const std::string& name) {
    HexImage img;
    std::string line;
    size_t lineno = 0;
    uint32_t base = 0;
    bool end = false;
    auto fail = [&](const std::string& why) { throw HexError(name + ":" + std::to_string(lineno) + ": " + why); };
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        if (end) fail("data after the end-of-file record");
        if (line[0] != ':') fail("does not start with ':' (not an Intel HEX record)");
        for (size_t i = 1; i < line.size(); ++i)
            if (nibble(line[i]) < 0)
                fail(std::string("'") + (std::isprint(static_cast<unsigned char>(line[i])) ? line[i] : '?') +
                     "' at column " + std::to_string(i + 1) + " is not a hex digit");
        if ((line.size() - 1) % 2) fail("odd number of hex digits (" + std::to_string(line.size() - 1) + ")");
        std::vector<uint8_t> rec;
        for (size_t i = 1; i < line.size(); i += 2) rec.push_back(uint8_t(nibble(line[i]) << 4 | nibble(line[i + 1])));
        if (rec.size() < 5)
            fail("record of " + std::to_string(rec.size()) +
                 " bytes is too short (length, address, type and "
                 "checksum take 5)");
        const size_t len = rec[0];
        if (rec.size() != len + 5)
            fail("length field says " + std::to_string(len) + " data bytes, the record has " +
                 std::to_string(rec.size() - 5));
        uint8_t sum = 0;
        for (size_t i = 0; i + 1 < rec.size(); ++i) sum = uint8_t(sum + rec[i]);
        const uint8_t want = uint8_t(0x100 - sum);
        if (rec.back() != want)
            fail("checksum mismatch (the record says " + hex2(rec.back()) + ", its bytes need " + hex2(want) + ")");
        const unsigned type = rec[3];
        const uint32_t addr = (uint32_t(rec[1]) << 8) | rec[2];
        const uint8_t* data = rec.data() + 4;
        auto need_len = [&](size_t n) {
            if (len != n)
                fail(std::string(std::string_view("aeiou").find(type_name(type)[0]) != std::string_view::npos ? "an "
                                                                                                              : "a ") +
                     type_name(type) + " record carries " + std::to_string(n) + " data bytes, this one " +
                     std::to_string(len));
        };
        switch (type) {
        case 0x00:
            if (len) img.chunks.push_back(HexChunk{base + addr, std::vector<uint8_t>(data, data + len), lineno});
            break;
        case 0x01:
            need_len(0);
            end = true;
            break;
        case 0x02:
            need_len(2);
            base = ((uint32_t(data[0]) << 8) | data[1]) << 4;
            break;
        case 0x04:
            need_len(2);
            base = ((uint32_t(data[0]) << 8) | data[1]) << 16;
            break;
        case 0x03:
        case 0x05:
            need_len(4);  // a start address: the bootloader has no use for it
            break;
        default: fail("unknown record type " + hex2(type));
        }
    }
    if (!end)
        throw HexError(name + ": no end-of-file record after line " + std::to_string(lineno) + " (truncated file?)");
    std::stable_sort(img.chunks.begin(), img.chunks.end(),
                     [](const HexChunk& a, const HexChunk& b) { return a.address < b.address; });
    for (size_t i = 1; i < img.chunks.size(); ++i) {
        const HexChunk& a = img.chunks[i - 1];
        const HexChunk& b = img.chunks[i];
        if (b.address < a.address + a.bytes.size()) {
            const HexChunk& later = a.line > b.line ? a : b;
            const HexChunk& earlier = a.line > b.line ? b : a;
            throw HexError(name + ":" + std::to_string(later.line) + ": data at " + hex_addr(later.address) + "-" +
                           hex_addr(later.address + uint32_t(later.bytes.size()) - 1) + " overlaps line " +
                           std::to_string(earlier.line) + "'s");
        }
    }
    return img;
}

HexImage read_intel_hex(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw HexError("cannot read HEX file " + path);
    return parse_intel_hex(in, path);
}

}  // namespace gl::flash
