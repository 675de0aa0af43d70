#include "servo_frame.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>
#include "pins.h"

namespace gl {
namespace avr {

namespace {
ServoFrame g_frame;

// Event indices within a frame: 0 = next frame start, 1 = rise, 2..edges+1 = falls, edges+2 = half.
inline uint8_t half_index(const ServoSchedule& s) { return (uint8_t)(s.edges + 2); }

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
    k_ = 0;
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

void ServoFrame::build(const uint16_t* widths, ServoSchedule& out) {
    // Insertion sort of the enabled channels by width; equal widths share one edge.
    out.set_d = 0;
    out.set_b = 0;
    out.edges = 0;
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        uint16_t w = widths[ch];
        if (w == 0) continue;
        uint8_t bd = servo_portd_bit(ch), bb = servo_portb_bit(ch);
        out.set_d |= bd;
        out.set_b |= bb;
        uint16_t at = (uint16_t)(w * kCountsPerUs - kFallTrimCounts);
        uint8_t i = 0;
        while (i < out.edges && out.edge[i].at < at) ++i;
        if (i < out.edges && out.edge[i].at == at) {
            out.edge[i].clear_d |= bd;
            out.edge[i].clear_b |= bb;
            continue;
        }
        for (uint8_t j = out.edges; j > i; --j) out.edge[j] = out.edge[j - 1];
        out.edge[i].at = at;
        out.edge[i].clear_d = bd;
        out.edge[i].clear_b = bb;
        ++out.edges;
    }
}

void ServoFrame::publish() {
    if (!dirty_) return;
    // Retract a schedule not yet taken, so the newest widths always win; while swap_pending_
    // is 0 the handler never touches the spare buffer, so it can be rebuilt safely.
    swap_pending_ = 0;
    build(width_us_, schedule_[active_ ^ 1]);
    dirty_ = false;
    swap_pending_ = 1;          // single byte store: the handler sees all or nothing
}

bool ServoFrame::take_tick() {
    if (!tick_pending_) return false;
    tick_pending_ = 0;
    return true;
}

uint16_t ServoFrame::event_time(uint8_t k) const {
    const ServoSchedule& s = schedule_[active_];
    if (k == 0) return (uint16_t)(base_ + kFrameCounts);
    if (k == 1) return (uint16_t)(base_ + kRiseCounts);
    if (k < half_index(s)) return (uint16_t)(base_ + kRiseCounts + s.edge[k - 2].at);
    return (uint16_t)(base_ + kHalfFrameCounts);
}

void ServoFrame::raise_tick() {
    if (tick_pending_) ++overruns_;
    tick_pending_ = 1;
}

void ServoFrame::on_compare() {
    for (;;) {
        uint8_t k = k_;
        bool edge_next;
        if (k == 0) {
            // Frame start: no pin edge, the compare fired on the exact count.
            base_ = (uint16_t)(base_ + kFrameCounts);
            frame_start_us_ += kFrameCounts / kCountsPerUs;
            raise_tick();
            k_ = 1;
            edge_next = true;
        } else if (k == 1) {
            if (swap_pending_) {        // the double-buffer swap happens only here
                active_ ^= 1;
                swap_pending_ = 0;
            }
            const ServoSchedule& s = schedule_[active_];
            wait_until((uint16_t)(base_ + kRiseCounts));
            PORTD |= s.set_d;
            PORTB |= s.set_b;
            k_ = 2;
            edge_next = s.edges > 0;
        } else {
            const ServoSchedule& s = schedule_[active_];
            if (k < half_index(s)) {
                const ServoEdge& e = s.edge[k - 2];
                wait_until((uint16_t)(base_ + kRiseCounts + e.at));
                PORTD &= (uint8_t)~e.clear_d;
                PORTB &= (uint8_t)~e.clear_b;
                k_ = (uint8_t)(k + 1);
                edge_next = k_ < half_index(s);
            } else {
                raise_tick();           // half frame
                k_ = 0;
                edge_next = false;
            }
        }
        // Arm the next event: early for an edge (the handler spins onto its exact count), exactly
        // for the others. If it is already too close, produce it in this same run.
        uint16_t t = event_time(k_);
        uint16_t wake = (uint16_t)(t - (edge_next ? kWakeLead : 0));
        if ((int16_t)(wake - TCNT1) > 8) {
            OCR1A = wake;
            return;
        }
        if (!edge_next) wait_until(t);
    }
}

}  // namespace avr
}  // namespace gl

ISR(TIMER1_COMPA_vect) { gl::avr::servo_frame().on_compare(); }
