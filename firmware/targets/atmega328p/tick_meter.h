// Cost of the control tick measured on the chip, in CPU cycles (Timer1 counts x 8, so an 8-cycle
// resolution). The simavr board measures the same thing exactly from the tick-busy pin.
#pragma once
#include <stdint.h>

namespace gl {
namespace avr {

struct TickMeter {
    uint32_t ticks = 0;
    uint32_t max_cycles = 0;
    uint32_t sum_cycles_lo = 0;  // sum over the ticks counted, wraps after ~2^32 cycles (268 s)

    void add(uint16_t timer_counts) {
        uint32_t c = (uint32_t)timer_counts * 8u;
        ++ticks;
        if (c > max_cycles) max_cycles = c;
        sum_cycles_lo += c;
    }
    void reset() {
        ticks = 0;
        max_cycles = 0;
        sum_cycles_lo = 0;
    }
    uint32_t mean_cycles() const { return ticks ? sum_cycles_lo / ticks : 0; }
};

inline TickMeter& tick_meter() {
    static TickMeter m;
    return m;
}

}  // namespace avr
}  // namespace gl
