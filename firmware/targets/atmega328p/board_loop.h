// The main loop every firmware image on this board runs: bring up the peripherals, hand the
// Board to the application, then poll it continuously and tick it from the Timer1 frame.
// App is gl::Firmware for the real image (or a bench / bring-up program with the same three calls).
#pragma once
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>
#include "eeprom_storage.h"
#include "hal.h"
#include "pins.h"
#include "servo_frame.h"
#include "system.h"
#include "tick_meter.h"
#include "twi_master.h"
#include "usart.h"

namespace gl {
namespace avr {

struct BoardParts {
    EepromStorage eeprom;
    AvrSystem system;
    hal::Board board{servo_frame(), usart0(), twi_master(), servo_frame(), eeprom, system};
};

inline void start_peripherals(BoardParts& parts) {
    servo_frame().begin();
    usart0().begin();
    twi_master().begin();
    sei();
    parts.system.begin();
}

// One pass of the loop: poll, and tick when the frame timer says so. The tick-busy pin (D12)
// brackets the tick so its cost can be measured from outside (a scope on a real board, the
// simulated board in avr_bench); kMeter also counts it on the chip (tick_meter(), for a program
// that can report it: the bring-up monitor's T; the firmware has no message for it and saves the
// RAM). The application kicks the watchdog at the end of its tick and nowhere else
// (gl::Firmware::tick), so a hung tick or a main loop that stopped ticking resets the board.
template <bool kMeter = false, class App>
inline void loop_once(App& app, BoardParts&) {
    app.poll();
    const uint8_t flags = servo_frame().take_tick();
    if (flags) {
        PORTB = (uint8_t)(PORTB | _BV(kTickPinBit));
        const uint16_t t0 = kMeter ? TCNT1 : 0;
        app.tick((flags & kTickFrameStart) != 0);
        servo_frame().publish();  // planning the frame is part of the tick's cost
        const uint16_t t1 = kMeter ? TCNT1 : 0;
        PORTB &= (uint8_t)~_BV(kTickPinBit);
        if (kMeter) tick_meter().add((uint16_t)(t1 - t0));
    }
}

}  // namespace avr
}  // namespace gl
