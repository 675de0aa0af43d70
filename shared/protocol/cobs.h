// Consistent Overhead Byte Stuffing (Cheshire & Baker 1999): removes every 0x00 from a block so
// that 0x00 can delimit frames on the serial line. Overhead is at most one byte per 254 bytes
// plus one, so it is bounded and known at compile time.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace gl {
namespace proto {

// Worst-case encoded size of n input bytes (without the 0x00 delimiter).
constexpr size_t cobs_max_encoded(size_t n) { return n + n / 254 + 1; }

// Encodes n bytes from in into out. Returns the encoded length (>= 1), or 0 when out_cap is too
// small. Does not write the frame delimiter. in and out must not overlap.
size_t cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap);

// Decodes n encoded bytes (without the delimiter) into out. Returns the decoded length, or 0
// when the input is malformed (contains 0x00, a block runs past the end, empty input) or does
// not fit in out_cap. A decoded length of 0 is therefore indistinguishable from an error; no
// frame of this protocol is empty, so it does not matter here. in and out must not overlap.
size_t cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap);

}  // namespace proto
}  // namespace gl
