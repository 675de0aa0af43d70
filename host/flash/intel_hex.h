// Intel HEX reader: every record checked (start code, hex digits, length field, checksum, record
// type and the length that type requires, one end-of-file record and nothing after it, no two
// data records writing the same byte). Errors name the file and line: "fw.hex:12: checksum ...".
#pragma once
#include <cstddef>
#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gl::flash {

struct HexError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One data record: its absolute address (extended address records applied) and bytes.
struct HexChunk {
    uint32_t address;
    std::vector<uint8_t> bytes;
    size_t line;
};

struct HexImage {
    std::vector<HexChunk> chunks;  // sorted by address, non-overlapping
    size_t data_bytes() const;     // bytes the data records carry
    uint32_t end() const;          // one past the highest byte written (0 if none)
    // The image as flash contents of `size` bytes, unwritten bytes = fill. Throws HexError when
    // the image reaches past size.
    std::vector<uint8_t> flat(uint32_t size, uint8_t fill = 0xFF) const;
};

// name: what errors call the input (the file's path).
HexImage parse_intel_hex(std::istream& in, const std::string& name);
HexImage read_intel_hex(const std::string& path);

}  // namespace gl::flash
