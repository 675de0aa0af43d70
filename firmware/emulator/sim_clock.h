// hal::Clock for the emulator. Realtime: microseconds of std::chrono::steady_clock since the
// clock was made. Stepped: virtual time that moves only when the caller advances it, so a test
// or an in-process simulator decides how fast the firmware lives.
#pragma once
#include <chrono>
#include <cstdint>

#include "core/hal.h"

namespace gl::emu {

enum class ClockMode { realtime, stepped };

class SimClock final : public hal::Clock {
public:
    explicit SimClock(ClockMode mode);

    uint32_t micros() const override { return static_cast<uint32_t>(now_us()); }
    uint64_t now_us() const;  // 64-bit: never wraps in an emulator's lifetime
    ClockMode mode() const { return mode_; }
    // Stepped mode only: moves virtual time forward (throws in realtime mode).
    void advance_us(uint64_t dt);

private:
    ClockMode mode_;
    std::chrono::steady_clock::time_point start_;
    uint64_t virtual_us_ = 0;
};

}  // namespace gl::emu
