// The robot firmware on the ATmega328P: the core's gl::Firmware on this board's HAL.
// The Firmware object is a global (it counts in the static-RAM budget, not on the stack; a
// function-local static would also cost a guard variable).
#include "board_loop.h"
#include "core/firmware.h"

// The receive ring (usart.h) holds the longest command whole: SET_GAIT, COBS-encoded, delimiter.
static_assert(gl::avr::kUartRxSize - 1 >=
                  gl::proto::cobs_max_encoded(gl::proto::kFrameHeaderSize + gl::proto::kGaitWireSize +
                                              gl::proto::kFrameCrcSize) +
                      1,
              "a command frame fits the receive ring");

namespace {
gl::avr::BoardParts g_parts;
// The board is bound at compile time (bound_board.h): any hal::Board names the same drivers, and
// a constant one keeps the firmware object a constant too (all zero: .bss, no start-up code).
constexpr gl::hal::Board kBoard{};
gl::Firmware g_firmware(kBoard);
}  // namespace

// OS_main: main never returns, so it saves none of the registers it uses.
__attribute__((OS_main)) int main() {
    gl::avr::start_peripherals(g_parts);
    g_firmware.begin();
    for (;;) gl::avr::loop_once(g_firmware, g_parts);
}
