// The real firmware core (gl::Firmware, firmware/core/firmware.h) behind FirmwareInstance:
// the same object the ATmega328P target builds, here on the emulator's HAL.
#include "core/firmware.h"

#include "firmware_instance.h"

namespace gl::emu {
namespace {

class RealFirmware final : public FirmwareInstance {
public:
    explicit RealFirmware(const hal::Board& board) : fw_(board) {}
    void begin() override { fw_.begin(); }
    void poll() override { fw_.poll(); }
    void tick(bool frame_start) override { fw_.tick(frame_start); }
    const Firmware* real() const override { return &fw_; }

private:
    Firmware fw_;
};

}  // namespace

std::unique_ptr<FirmwareInstance> make_real_firmware(const hal::Board& board) {
    return std::make_unique<RealFirmware>(board);
}

}  // namespace gl::emu
