// Board time as every thread of the sim world sees it: seconds since start().
//
// Threads: the loop thread stores the board clock after each physics step (set_us); any thread
// reads it (SimWorld::time_s() and wait_until() on host threads, the pose queue for its
// virtual-time deadlines). One atomic, no lock.
#pragma once
#include <atomic>
#include <cstdint>

namespace gl::simworld {

class VirtualClock {
public:
    void set_us(uint64_t us) { us_.store(us, std::memory_order_release); }
    double now_s() const { return us_.load(std::memory_order_acquire) * 1e-6; }

private:
    std::atomic<uint64_t> us_{0};
};

}  // namespace gl::simworld
