// hal::System: the reset cause and the watchdog.
//
// The reset flags (MCUSR) are captured before main() in .init3 and MCUSR is cleared, which also
// stops a watchdog reset from looping (the watchdog stays enabled after a watchdog reset until
// WDRF is cleared). Optiboot (Uno) clears MCUSR itself and hands the value over in r2, so r2 is
// used when MCUSR reads zero.
#pragma once
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

// Fill byte of the free RAM painted at boot (see system.cpp): a stack high-water mark.
constexpr uint8_t kStackPaint = 0xC5;

// hal::System's calls, bound at compile time (core/hal.h, bound_board.h): static, the state is
// the chip's.
class AvrSystem {
public:
    static void begin();  // starts the watchdog (1 s, see system.cpp)
    static hal::ResetCause reset_cause();
    static void watchdog_kick();
    static uint8_t reset_flags();  // raw MCUSR bits captured at boot
};

// Maps MCUSR bits to a cause; the strongest evidence wins (a watchdog or brown-out reset also
// shows the flags of earlier resets if nobody cleared them).
hal::ResetCause reset_cause_from_mcusr(uint8_t mcusr);

}  // namespace avr
}  // namespace gl
