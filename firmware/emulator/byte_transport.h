// Where the emulated UART's wire goes: a pseudo-terminal (the standalone emulator), or an
// in-memory pipe (a physics twin or trainer that embeds the board in its own process).
// Both ends are non-blocking: the emulated line never waits for the host.
#pragma once
#include <cstddef>
#include <cstdint>

namespace gl::emu {

class ByteTransport {
public:
    virtual ~ByteTransport() = default;
    // Bytes the host sent, up to max; 0 when none are waiting.
    virtual size_t read_some(uint8_t* buf, size_t max) = 0;
    // Offers n bytes to the host; returns how many were taken (a full pipe takes fewer).
    virtual size_t write_some(const uint8_t* buf, size_t n) = 0;
    // Housekeeping the transport needs now and then (called once per emulator step).
    virtual void service() {}
};

}  // namespace gl::emu
