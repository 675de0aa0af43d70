#include "servo_frame.h"
#include "barrier.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>
#include "pins.h"

namespace gl {
namespace avr {

namespace {
ServoFrame g_frame;
ServoSchedule g_schedule[3];   // .bss: see ServoFrame's last member

// Busy-waits until TCNT1 has reached t (modulo 2^16). Each pass reads TCNT1 in a few cycles,
// so the edge lands within half a microsecond of t.
inline void wait_until(uint16_t t) {
    while ((int16_t)(TCNT1 - t) < 0) {
    }
}
}  // namespace

ServoFrame& servo_frame() { return g_frame; }

void ServoFrame::begin() {
    PORTD &= (uint8_t)~kServoPortDMask;
    PORTB &= (uint8_t)~(kServoPortBMask | _BV(kTickPinBit));
    DDRD |= kServoPortDMask;
    DDRB |= kServoPortBMask | _BV(kTickPinBit) | _BV(kLedPinBit);
    TCCR1A = 0;                 // normal mode: free-running 16-bit counter, OC1A/B disconnected
    TCCR1B = _BV(CS11);         // F_CPU / 8 = 0.5 us per count
    TCNT1 = 0;
    // The first frame starts at count 5000; base_ is the start of the (virtual) frame before it.
    phase_ = 0;
    base_ = (uint16_t)(5000u - kFrameCounts);
    frame_start_us_ = 0;
    OCR1A = 5000u;
    TIFR1 = _BV(OCF1A);
    TIMSK1 = _BV(OCIE1A);
}

uint32_t ServoFrame::micros() const {
    uint32_t start_us;
    uint16_t base, now;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        start_us = frame_start_us_;
        base = base_;
        now = TCNT1;
    }
    // base_ is the latest frame start, so now - base is in [0, 40000] plus handler lateness.
    return start_us + (uint16_t)(now - base) / kCountsPerUs;
}

void ServoFrame::set_pulse_us(uint8_t channel, uint16_t width_us) {
    if (channel >= hal::kServoCount) return;
    if (width_us != 0) {
        if (width_us < kMinPulseUs) width_us = kMinPulseUs;
        if (width_us > kMaxPulseUs) width_us = kMaxPulseUs;
    }
    if (width_us_[channel] != width_us) {
        width_us_[channel] = width_us;
        dirty_ = true;
    }
}

namespace {
// Adds a toggle at time t to the sorted schedule, sharing the write of an edge at the same time.
void add_edge(ServoSchedule& out, uint16_t t, uint8_t d, uint8_t b) {
    uint8_t i = 0;
    const uint16_t b_bits = (uint16_t)((uint16_t)b << 13);
    while (i < out.edges && out.edge[i].at() < t) ++i;
    if (i < out.edges && out.edge[i].at() == t) {
        out.edge[i].toggle_d |= d;
        out.edge[i].at_b |= b_bits;
        return;
    }
    for (uint8_t j = out.edges; j > i; --j) out.edge[j] = out.edge[j - 1];
    out.edge[i].at_b = (uint16_t)(t | b_bits);
    out.edge[i].toggle_d = d;
    ++out.edges;
}

// True when an edge at t could share a write or is at least kMinGapCounts from every edge.
// The schedule is sorted by time: edges before t - gap are skipped, the scan stops at t + gap.
bool slot_free(const ServoSchedule& s, uint16_t t) {
    for (uint8_t i = 0; i < s.edges; ++i) {
        const uint16_t a = s.edge[i].at();
        if ((uint16_t)(a + kMinGapCounts) <= t) continue;   // far before (a + gap never wraps)
        if (a >= (uint16_t)(t + kMinGapCounts)) break;      // this and all later ones are far after
        if (a != t) return false;
    }
    return true;
}
}  // namespace

void ServoFrame::build(const uint16_t* widths, ServoSchedule& out) {
    out.edges = 0;
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        uint16_t w = widths[ch];
        if (w == 0) continue;
        uint16_t len = (uint16_t)(w * kCountsPerUs);   // rises and falls run the same code: no trim
        // First offset (multiple of the gap) where both edges fit; 40 gaps = 960 us at most,
        // so the last fall stays before 3 + 0.96 + 2.5 ms, far from the half-frame event.
        uint16_t o = 0;
        for (uint8_t k = 0; k < 40; ++k, o = (uint16_t)(o + kMinGapCounts))
            if (slot_free(out, o) && slot_free(out, (uint16_t)(o + len))) break;
        uint8_t d = servo_portd_bit(ch), b = servo_portb_bit(ch);
        add_edge(out, o, d, b);
        add_edge(out, (uint16_t)(o + len), d, b);
    }
}

void ServoFrame::publish() {
    if (!dirty_) return;
    uint8_t a, r;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        a = active_;
        r = ready_;
    }
    // The buffer neither playing nor waiting. The handler only ever switches active_ to ready_,
    // so it stays free while it is planned, even if the handler takes ready_ meanwhile.
    uint8_t b = 0;
    while (b == a || b == r) ++b;
    build(width_us_, g_schedule[b]);
    dirty_ = false;
    compiler_barrier();         // the schedule is whole before it is offered
    ready_ = b;                 // single byte store: the handler sees all or nothing
}

uint8_t ServoFrame::take_tick() {
    if (!tick_pending_) return 0;
    uint8_t t;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {   // a frame-start flag raised between read and clear is not lost
        t = tick_pending_;
        tick_pending_ = 0;
    }
    return t;
}

void ServoFrame::raise_tick(uint8_t flag) {
    if (tick_pending_) ++overruns_;
    // Or'ed: a late frame-start tick still runs the motion when the half-frame one catches it up.
    tick_pending_ = (uint8_t)(tick_pending_ | flag);
}

// Phases of the frame (phase_): 0 = waiting for the frame start, 1 = waiting for the rise slot,
// 2 = waiting for edge i_, 3 = waiting for the half frame.
void ServoFrame::on_compare() {
    switch (phase_) {
    case 0:
        // Frame start: no pin edge, the compare fired on the exact count.
        base_ = (uint16_t)(base_ + kFrameCounts);
        frame_start_us_ += kFrameCounts / kCountsPerUs;
        raise_tick(kTickFrameStart);
        phase_ = 1;
        OCR1A = (uint16_t)(base_ + kRiseCounts - kWakeLead);
        return;
    case 1:
        // The double-buffer swap happens only here: all servo pins are low, and the tick raised
        // at the frame start (3 ms ago) has normally published this frame's widths.
        if (ready_ != kNoSchedule) {
            active_ = ready_;
            ready_ = kNoSchedule;
        }
        i_ = 0;
        phase_ = 2;
        break;
    case 2:
        break;
    default:
        raise_tick(kTickMidFrame);   // half frame
        phase_ = 0;
        OCR1A = (uint16_t)(base_ + kFrameCounts);
        return;
    }
    const ServoSchedule& s = g_schedule[active_];
    const uint16_t t0 = (uint16_t)(base_ + kRiseCounts);
    uint8_t i = i_;
    while (i < s.edges) {
        // Spin onto the exact count; stay for the next edge only if it is too close to leave
        // (kMinGapCounts keeps distinct edges apart, so this is rare).
        // Both masks unpacked before the wait: after it, only the two port writes.
        const ServoEdge& e = s.edge[i];
        const uint8_t d = e.toggle_d, b = e.toggle_b();
        wait_until((uint16_t)(t0 + e.at()));
        PORTD ^= d;
        PORTB ^= b;
        ++i;
        if (i >= s.edges) break;
        uint16_t wake = (uint16_t)(t0 + s.edge[i].at() - kWakeLead);
        if ((int16_t)(wake - TCNT1) > 8) {
            i_ = i;
            OCR1A = wake;
            return;
        }
    }
    phase_ = 3;
    OCR1A = (uint16_t)(base_ + kHalfFrameCounts);
}

}  // namespace avr
}  // namespace gl

ISR(TIMER1_COMPA_vect) { gl::avr::servo_frame().on_compare(); }
