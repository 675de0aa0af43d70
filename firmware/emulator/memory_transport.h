// In-process wire to an emulated board: the host side writes and reads byte vectors, the board
// side is a ByteTransport. Thread-safe, so a board running in realtime on its own thread can
// talk to a host on another. The board-to-host direction is bounded (like the host's serial
// driver buffer): when the host does not read, new bytes are lost, never blocked on.
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "byte_transport.h"

namespace gl::emu {

class MemoryTransport final : public ByteTransport {
public:
    explicit MemoryTransport(size_t to_host_capacity = 65536) : capacity_(to_host_capacity) {}

    // Host side.
    void host_write(const uint8_t* buf, size_t n);
    void host_write(const std::vector<uint8_t>& bytes) { host_write(bytes.data(), bytes.size()); }
    std::vector<uint8_t> host_read(size_t max = SIZE_MAX);
    size_t host_pending() const;

    // Board side.
    size_t read_some(uint8_t* buf, size_t max) override;
    size_t write_some(const uint8_t* buf, size_t n) override;

private:
    mutable std::mutex mu_;
    size_t capacity_;
    std::deque<uint8_t> to_board_;
    std::deque<uint8_t> to_host_;
};

}  // namespace gl::emu
