// Timer1 does three jobs on this board, all locked to one 20 ms servo frame:
//  - the nine servo pulses (500..2500 us, 0.5 us resolution: Timer1 at F_CPU/8),
//  - the 100 Hz control tick (a flag raised at frame offsets 0 and 10 ms),
//  - the microsecond clock (frames counted in software plus TCNT1).
//
// Frame layout (offsets from frame start, in 0.5 us timer counts):
//     0          frame start: tick flag, frame counter (no pin edge)
//     kRise+o_c  channel c rises (o_c = 0 for most channels, see below)
//     +w_c       and falls after exactly its width
//     20000      half frame: second tick flag of the frame
//     40000      next frame start
// Two edges closer than kMinGapCounts (but not simultaneous) cannot both be exact: the handler
// needs ~2 us per port write. So the schedule builder moves a whole pulse (rise and fall
// together, so its width is untouched) by multiples of kMinGapCounts until every pair of
// distinct edge times is at least that far apart; simultaneous edges share one port write.
// Servos only care about the width, not where in the 20 ms frame the pulse sits.
// kRise is 3 ms after the frame start, so the tick raised at offset 0 (the core's motion tick,
// take_tick()'s kTickFrameStart) normally has computed and published its servo widths before the
// pulses of the same frame begin: a pulse is normally 3 ms younger than the pose behind it, and
// never more than one frame older.
//
// Jitter-free edges with plain GPIO: the compare interrupt is armed kWakeLead counts before an
// edge, and the handler busy-waits on TCNT1 for the exact count before writing the port. Any other
// interrupt handler or critical section shorter than kWakeLead (32 us) minus this handler's own
// entry (~6 us) therefore delays nothing. The cost: up to ~30 us of spinning per edge group, at
// most ~1.5 % of the CPU for nine distinct widths.
// Edges closer together than that are produced in one handler run.
//
// Triple buffering: set_pulse_us() only records widths; publish() (main loop, after a tick) sorts
// them into a schedule neither playing nor waiting and then marks it ready in one byte store; the
// handler switches to the ready schedule just before the next pulses begin (all pins low), so a
// mid-frame update never cuts a pulse short or doubles it, and a publish that is still planning
// when the pulses begin never withdraws the schedule published before it (with two buffers the
// spare would have to be retracted while it is rebuilt, and a tick ending just before the rise
// would leave the frame with the widths of two ticks ago).
#pragma once
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

constexpr uint16_t kCountsPerUs = 2;          // Timer1 prescaler 8 at 16 MHz
constexpr uint16_t kFrameCounts = 40000;      // 20 ms
constexpr uint16_t kHalfFrameCounts = 20000;  // 10 ms: tick period
constexpr uint16_t kRiseCounts = 6000;        // 3 ms: pulses start here
constexpr uint16_t kWakeLead = 64;            // 32 us early wake-up before an edge
constexpr uint16_t kMinPulseUs = 500;         // hardware limits, whatever the calibration says
constexpr uint16_t kMaxPulseUs = 2500;

// take_tick()'s flags: the tick raised at the half frame, and the one at the frame start (the
// core's motion tick: its widths go out at this frame's rise, kRiseCounts later).
constexpr uint8_t kTickMidFrame = 1;
constexpr uint8_t kTickFrameStart = 2;

constexpr uint16_t kMinGapCounts = 48;  // 24 us between distinct edge times
constexpr uint8_t kMaxEdges = 2 * hal::kServoCount;
constexpr uint16_t kEdgeAtMask = 0x1FFF;
static_assert((hal::kServoCount - 1) * kMinGapCounts + kMaxPulseUs * kCountsPerUs <= kEdgeAtMask,
              "an edge time fits 13 bits (build() moves a pulse by at most 8 gaps)");

// One port write: the pins to toggle at a count after kRise. The handler owns the servo pins
// and all are low at the frame start, so a toggle is a rise or a fall as planned. Three bytes
// (the schedules are 3 x 18 edges of a 2 KB MCU's RAM): the time needs 13 bits (the last fall
// comes at most 8 gaps + 2500 us = 5384 counts after kRise), the port B pins (PB0..PB2) ride in
// the top three.
struct ServoEdge {
    uint16_t at_b;     // count after kRise (bits 0..12), PB0..PB2 toggles (bits 13..15)
    uint8_t toggle_d;  // PD2..PD7 toggles
    uint16_t at() const { return (uint16_t)(at_b & kEdgeAtMask); }
    uint8_t toggle_b() const { return (uint8_t)((uint8_t)(at_b >> 8) >> 5); }
};

struct ServoSchedule {
    uint8_t edges;  // number of valid entries in edge[], sorted by time
    ServoEdge edge[kMaxEdges];
};

// The board's hal::Clock and hal::ServoOutputs, bound at compile time (bound_board.h): no virtual
// calls, and an object of zeros (.bss, no start-up copy).
class ServoFrame {
public:
    void begin();  // configure Timer1 and the pins
    uint32_t micros() const;
    void set_pulse_us(uint8_t channel, uint16_t width_us);

    // Main loop, after each tick: hands the widths set since the last call to the timer; they
    // take effect at the next rise (a newer publish replaces one not yet taken). The hand-over
    // is atomic at the end of the call (one byte store), however long planning takes.
    void publish();
    // Once per tick period: the tick's flags (kTickMidFrame, kTickFrameStart, or both when the
    // control loop fell behind), 0 when none is pending; clears them. overruns() counts ticks
    // raised while the previous one was still pending.
    uint8_t take_tick();
    uint16_t overruns() const { return overruns_; }
    uint16_t width_us(uint8_t channel) const { return channel < hal::kServoCount ? width_us_[channel] : 0; }

    void on_compare();  // Timer1 COMPA handler body

private:
public:
    // Plans the frame for these widths (0 = off); exposed for tests and benches.
    static void build(const uint16_t* widths, ServoSchedule& out);
private:
    void raise_tick(uint8_t flag);

    uint16_t width_us_[hal::kServoCount] = {};
    bool dirty_ = false;
    // Triple buffer: the handler plays schedule_[active_]; ready_ is 1 + the newest complete one
    // not yet taken (kNoSchedule if none); publish() plans into the third, which neither touches.
    static constexpr uint8_t kNoSchedule = 0;
    volatile uint8_t active_ = 0;
    volatile uint8_t ready_ = kNoSchedule;
    volatile uint8_t tick_pending_ = 0;
    volatile uint16_t overruns_ = 0;
    // Handler state: latest frame start (TCNT1 value), micros() at base_, frame phase, next edge.
    volatile uint16_t base_ = 0;
    volatile uint32_t frame_start_us_ = 0;
    uint8_t phase_ = 0;
    uint8_t i_ = 0;
    // The three schedules live outside the object (servo_frame.cpp), in .bss as well.
};

ServoFrame& servo_frame();

}  // namespace avr
}  // namespace gl
