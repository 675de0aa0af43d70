#include "system.h"
#include <avr/io.h>
#include <avr/wdt.h>

namespace {
uint8_t g_mcusr __attribute__((section(".noinit")));
}

extern "C" uint8_t _end;  // linker: first byte after .data, .bss and .noinit

// Runs before the C++ constructors and main(), with r2 still as the bootloader left it.
// Also paints the free RAM between the statics and the stack with gl::avr::kStackPaint, so the
// deepest stack use can be read off afterwards (by the simulated board, or by a debugger on a
// real one): the lowest byte that is no longer paint is where the stack reached.
extern "C" void gl_capture_reset_flags(void) __attribute__((naked, used, section(".init3")));
extern "C" void gl_capture_reset_flags(void) {
    for (uint8_t* p = &_end; p < reinterpret_cast<uint8_t*>(SP); ++p) *p = gl::avr::kStackPaint;
    uint8_t flags = MCUSR;
    if (flags == 0) {
        uint8_t r2;
        __asm__ __volatile__("mov %0, r2" : "=r"(r2));
        flags = r2 & 0x0F;
    }
    g_mcusr = flags;
    MCUSR = 0;
    wdt_disable();
}

namespace gl {
namespace avr {

hal::ResetCause reset_cause_from_mcusr(uint8_t mcusr) {
    if (mcusr & _BV(WDRF)) return hal::ResetCause::watchdog;
    if (mcusr & _BV(BORF)) return hal::ResetCause::brown_out;
    if (mcusr & _BV(EXTRF)) return hal::ResetCause::external;
    if (mcusr & _BV(PORF)) return hal::ResetCause::power_on;
    return hal::ResetCause::unknown;
}

// 1 s (1.024 s on the chip's 128 kHz oscillator). Only a completed tick feeds it
// (gl::Firmware::tick), so it must outlast the longest stretch without one: a single command
// (poll() lets a tick run after any command that took a tick period or longer), the longest being
// a SAVE_CALIBRATION that rewrites the whole 134-byte record at 3.4 ms a byte, ~460 ms (the HIL
// suite times it); SET_GAIT's path check takes ~110 ms. A stopped tick resets the board within it.
void AvrSystem::begin() { wdt_enable(WDTO_1S); }

hal::ResetCause AvrSystem::reset_cause() { return reset_cause_from_mcusr(g_mcusr); }

uint8_t AvrSystem::reset_flags() { return g_mcusr; }

void AvrSystem::watchdog_kick() { wdt_reset(); }

}  // namespace avr
}  // namespace gl
