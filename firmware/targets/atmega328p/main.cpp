// The robot firmware on the ATmega328P: the core's gl::Firmware on this board's HAL.
// The Firmware object is static (it counts in the 1 KB static-RAM budget, not on the stack).
#include "board_loop.h"
#include "core/firmware.h"

namespace {
gl::avr::BoardParts g_parts;
}

int main() {
    gl::avr::start_peripherals(g_parts);
    static gl::Firmware firmware(g_parts.board);
    firmware.begin();
    for (;;) gl::avr::loop_once(firmware, g_parts);
}
