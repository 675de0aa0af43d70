// The few C++ runtime hooks avr-gcc expects when there is no libstdc++: a pure virtual call
// (impossible unless memory is corrupt: stop, and let the watchdog reset the board) and the
// sized/unsized operator delete referenced by virtual destructors (never called: no heap).
#include <avr/interrupt.h>
#include <stddef.h>

extern "C" void __cxa_pure_virtual();
extern "C" void __cxa_pure_virtual() {
    cli();
    for (;;) {
    }
}

void operator delete(void*) noexcept {}
void operator delete(void*, size_t) noexcept {}
