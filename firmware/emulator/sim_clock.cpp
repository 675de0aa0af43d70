#include "sim_clock.h"

#include <stdexcept>

namespace gl::emu {

SimClock::SimClock(ClockMode mode) : mode_(mode), start_(std::chrono::steady_clock::now()) {}

uint64_t SimClock::now_us() const {
    if (mode_ == ClockMode::stepped) return virtual_us_;
    return static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start_).count());
}

void SimClock::advance_us(uint64_t dt) {
    if (mode_ != ClockMode::stepped)
        throw std::logic_error("SimClock::advance_us: the clock is realtime, only a stepped clock can be advanced");
    virtual_us_ += dt;
}

}  // namespace gl::emu
