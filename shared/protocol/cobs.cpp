#include "protocol/cobs.h"

namespace gl {
namespace proto {

size_t cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap) {
    if (out_cap == 0) return 0;
    size_t code_pos = 0;  // where the current block's code byte goes
    size_t w = 1;         // next write position
    uint8_t code = 1;     // 1 + number of data bytes in the current block
    for (size_t i = 0; i < n; ++i) {
        const uint8_t b = in[i];
        if (b != 0) {
            if (w >= out_cap) return 0;
            out[w++] = b;
            ++code;
        }
        // A zero ends the block (the zero is implied by a code < 0xFF); a full block of 254
        // data bytes ends it too (code 0xFF means "no implied zero").
        if (b == 0 || code == 0xFF) {
            out[code_pos] = code;
            code = 1;
            // The canonical form omits the empty block after a full block at the very end.
            if (b == 0 || i + 1 < n) {
                if (w >= out_cap) return 0;
                code_pos = w++;
            } else {
                return w;
            }
        }
    }
    out[code_pos] = code;
    return w;
}

size_t cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap) {
    size_t r = 0;
    size_t w = 0;
    if (n == 0) return 0;
    while (r < n) {
        const uint8_t code = in[r++];
        if (code == 0) return 0;
        const size_t run = static_cast<size_t>(code - 1);
        if (run > n - r) return 0;  // block runs past the end: truncated or corrupt
        if (run > out_cap - w) return 0;
        for (size_t k = 0; k < run; ++k) {
            const uint8_t b = in[r++];
            if (b == 0) return 0;
            out[w++] = b;
        }
        // Every block except a full one and the last one stands for a trailing zero.
        if (code != 0xFF && r < n) {
            if (w >= out_cap) return 0;
            out[w++] = 0;
        }
    }
    return w;
}

}  // namespace proto
}  // namespace gl
