// The real firmware core behind FirmwareInstance.
// TEMPORARY: gl::Firmware (firmware/core/firmware.h) is still being written by the lead; until
// it is defined this factory refuses clearly instead of running something else.
#include <stdexcept>

#include "firmware_instance.h"

namespace gl::emu {

std::unique_ptr<FirmwareInstance> make_real_firmware(const hal::Board&) {
    throw std::runtime_error("gaitlab-emu: gl::Firmware is not defined yet in firmware/core/firmware.h; "
                             "this build cannot run the real firmware");
}

}  // namespace gl::emu
