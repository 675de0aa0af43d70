// Timer1 does three jobs on this board, all locked to one 20 ms servo frame:
//  - the nine servo pulses (500..2500 us, 0.5 us resolution: Timer1 at F_CPU/8),
//  - the 100 Hz control tick (a flag raised at frame offsets 0 and 10 ms),
//  - the microsecond clock (frames counted in software plus TCNT1).
//
// Frame layout (offsets from frame start, in 0.5 us timer counts):
//     0        frame start: tick flag, frame counter (no pin edge)
//     kRise    all enabled servo pins go high together (one write per port)
//     kRise+w  each pin falls after its own width; equal widths fall in the same write
//     20000    half frame: second tick flag of the frame
//     40000    next frame start
// kRise is 3 ms after the frame start, so the tick raised at offset 0 normally has computed and
// published its servo widths before the pulses of the same frame begin: a pulse is never more
// than one tick older than the command behind it.
//
// Jitter-free edges with plain GPIO: the compare interrupt is armed kWakeLead counts before an
// edge, and the handler busy-waits on TCNT1 for the exact count before writing the port. Any other
// interrupt handler or critical section shorter than kWakeLead (12 us) therefore delays nothing.
// Edges closer together than that are produced in one handler run.
//
// Double buffering: set_pulse_us() only records widths; publish() (main loop, after a tick) sorts
// them into the spare schedule and flags it; the handler swaps schedules at the next frame start,
// so a mid-frame update never cuts a pulse short or doubles it.
#pragma once
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

constexpr uint16_t kCountsPerUs = 2;           // Timer1 prescaler 8 at 16 MHz
constexpr uint16_t kFrameCounts = 40000;       // 20 ms
constexpr uint16_t kHalfFrameCounts = 20000;   // 10 ms: tick period
constexpr uint16_t kRiseCounts = 6000;         // 3 ms: pulses start here
constexpr uint16_t kWakeLead = 24;             // 12 us early wake-up before an edge
// A falling edge runs ~10 cycles more code after its wait than the common rising edge (measured
// in simavr from the pin edges); ending each pulse one count early centres the width error.
constexpr uint16_t kFallTrimCounts = 1;
constexpr uint16_t kMinPulseUs = 500;          // hardware limits, whatever the calibration says
constexpr uint16_t kMaxPulseUs = 2500;

struct ServoEdge {
    uint16_t at;          // counts after the rise
    uint8_t clear_d;      // port D bits that fall here
    uint8_t clear_b;      // port B bits that fall here
};

struct ServoSchedule {
    uint8_t set_d;        // port D bits that rise at kRise
    uint8_t set_b;
    uint8_t edges;        // number of valid entries in edge[]
    ServoEdge edge[hal::kServoCount];
};

class ServoFrame final : public hal::Clock, public hal::ServoOutputs {
public:
    void begin();                                        // configure Timer1 and the pins
    uint32_t micros() const override;
    void set_pulse_us(uint8_t channel, uint16_t width_us) override;

    // Main loop, after each tick: hands the widths set since the last call to the timer; they
    // take effect at the next rise (a newer publish replaces one not yet taken).
    void publish();
    // True once per tick period; clears the flag. overruns() counts ticks raised while the
    // previous one was still pending (the control loop fell behind).
    bool take_tick();
    uint16_t overruns() const { return overruns_; }
    uint16_t width_us(uint8_t channel) const { return channel < hal::kServoCount ? width_us_[channel] : 0; }

    void on_compare();                                   // Timer1 COMPA handler body

private:
    static void build(const uint16_t* widths, ServoSchedule& out);
    uint16_t event_time(uint8_t k) const;
    void raise_tick();

    uint16_t width_us_[hal::kServoCount] = {};
    bool dirty_ = false;
    ServoSchedule schedule_[2] = {};
    volatile uint8_t active_ = 0;
    volatile uint8_t swap_pending_ = 0;
    volatile uint8_t tick_pending_ = 0;
    volatile uint16_t overruns_ = 0;
    // Handler state: latest frame start (TCNT1 value), next event index, micros() at base_.
    volatile uint16_t base_ = 0;
    volatile uint32_t frame_start_us_ = 0;
    uint8_t k_ = 0;
};

ServoFrame& servo_frame();

}  // namespace avr
}  // namespace gl
