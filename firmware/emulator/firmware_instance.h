// The program an emulated board runs, behind the three calls every target makes. The real one
// is gl::Firmware (make_real_firmware); tests may plug in a small program of their own to
// exercise one HAL piece in isolation.
#pragma once
#include <functional>
#include <memory>

#include "core/hal.h"

namespace gl {
class Firmware;
}

namespace gl::emu {

class FirmwareInstance {
public:
    virtual ~FirmwareInstance() = default;
    virtual void begin() = 0;  // once per boot
    virtual void poll() = 0;   // main loop
    // Every kTickPeriodUs; frame_start on every kTicksPerServoFrame-th (gl::Firmware::tick).
    virtual void tick(bool frame_start) = 0;
    // The real firmware object when this is one (for read-only inspection), else null.
    virtual const Firmware* real() const { return nullptr; }
};

using FirmwareFactory = std::function<std::unique_ptr<FirmwareInstance>(const hal::Board&)>;

// Builds the real firmware core (gl::Firmware) on a board.
std::unique_ptr<FirmwareInstance> make_real_firmware(const hal::Board& board);

}  // namespace gl::emu
