#include "memory_transport.h"

#include <algorithm>

namespace gl::emu {

void MemoryTransport::host_write(const uint8_t* buf, size_t n) {
    std::lock_guard<std::mutex> lock(mu_);
    to_board_.insert(to_board_.end(), buf, buf + n);
}

std::vector<uint8_t> MemoryTransport::host_read(size_t max) {
    std::lock_guard<std::mutex> lock(mu_);
    const size_t n = std::min(max, to_host_.size());
    std::vector<uint8_t> out(to_host_.begin(), to_host_.begin() + static_cast<std::ptrdiff_t>(n));
    to_host_.erase(to_host_.begin(), to_host_.begin() + static_cast<std::ptrdiff_t>(n));
    return out;
}

size_t MemoryTransport::host_pending() const {
    std::lock_guard<std::mutex> lock(mu_);
    return to_host_.size();
}

size_t MemoryTransport::read_some(uint8_t* buf, size_t max) {
    std::lock_guard<std::mutex> lock(mu_);
    const size_t n = std::min(max, to_board_.size());
    std::copy_n(to_board_.begin(), n, buf);
    to_board_.erase(to_board_.begin(), to_board_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
}

size_t MemoryTransport::write_some(const uint8_t* buf, size_t n) {
    std::lock_guard<std::mutex> lock(mu_);
    const size_t room = capacity_ > to_host_.size() ? capacity_ - to_host_.size() : 0;
    const size_t k = std::min(room, n);
    to_host_.insert(to_host_.end(), buf, buf + k);
    return k;
}

}  // namespace gl::emu
