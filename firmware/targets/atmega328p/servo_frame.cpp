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
ServoSchedule g_schedule[3];  // .bss: see ServoFrame's last member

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
    PORTB &= (uint8_t) ~(kServoPortBMask | _BV(kTickPinBit));
    DDRD |= kServoPortDMask;
    DDRB |= (uint8_t)(kServoPortBMask | _BV(kTickPinBit) | _BV(kLedPinBit));
    TCCR1A = 0;          // normal mode: free-running 16-bit counter, OC1A/B disconnected
    TCCR1B = _BV(CS11);  // F_CPU / 8 = 0.5 us per count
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
constexpr uint8_t kMaxShift = hal::kServoCount - 1;  // build() moves a pulse by at most this many gaps

// A channel's toggles as an edge stores them: hb = the port B pins in at_b's top three bits
// (bits 5..7 of its high byte), d = the port D pins. Unpacked once per pulse.
struct Toggles {
    uint8_t hb, d;
};
Toggles toggles_of(uint16_t mask) {
    Toggles m;
    m.hb = (uint8_t)((uint8_t)(mask >> 8) << 5);
    m.d = (uint8_t)mask;
    return m;
}
ServoEdge edge_at(uint16_t t, Toggles m) {
    ServoEdge e;
    e.at_b = (uint16_t)(t | (uint16_t)(m.hb << 8));
    e.toggle_d = m.d;
    return e;
}
// The toggles into an edge already planned (a shared write).
__attribute__((noinline)) void add_toggles(ServoEdge& e, Toggles m) {
    e.at_b = (uint16_t)(e.at_b | (uint16_t)(m.hb << 8));
    e.toggle_d = (uint8_t)(e.toggle_d | m.d);
}
static_assert((uint32_t)kMaxShift * kMinGapCounts + kMinGapCounts <= kMinPulseUs * kCountsPerUs,
              "every rise comes at least a gap before the shortest pulse's fall");
}  // namespace

// The pulses are planned shortest first. Every rise is at a multiple of the gap (slot k), and
// each fall either shares the latest fall's write or comes at least a gap after it; a pulse that
// would end too close moves by whole gaps (its rise with it, so its width is untouched). Taken
// in order of width, a pulse moves at most one gap further than the one before it, so the rises
// stay within kMaxShift gaps (192 us), before the shortest possible fall (500 us): rises and
// falls never meet, and the schedule is the rise slots in order, then the falls in order.
// The same bound keeps the rise slots in use contiguous (a pulse opens at most the next one), so
// the rises go straight into out.edge[k]; the falls are planned above every rise slot, from
// out.edge[kFallsAt], and moved down behind the rises at the end (no separate mask arrays).
// ~1,000 cycles for nine pulses.
__attribute__((noinline)) void ServoFrame::build(const uint16_t* widths, ServoSchedule& out) {
    uint8_t order[hal::kServoCount];  // the pulsing channels, shortest first (insertion sort)
    uint8_t n = 0;
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        const uint16_t w = widths[ch];
        if (w == 0) continue;
        uint8_t* p = order + n++;
        while (p != order && widths[p[-1]] > w) {
            *p = p[-1];
            --p;
        }
        *p = ch;
    }
    constexpr uint8_t kFallsAt = kMaxShift + 1;
    static_assert(kFallsAt + hal::kServoCount <= kMaxEdges, "the falls fit above every rise slot");
    ServoEdge* const fall = out.edge + kFallsAt;
    ServoEdge* end = fall;        // one past the latest fall
    ServoEdge* rises = out.edge;  // one past the rise slots in use
    uint8_t n_edges = 0;
    for (const uint8_t* o = order; o != order + n; ++o) {
        const uint8_t ch = *o;
        uint16_t t = (uint16_t)(widths[ch] * kCountsPerUs);  // rises and falls run the same code: no trim
        const Toggles m = toggles_of(servo_port_mask(ch));
        ServoEdge* slot = out.edge;  // the rise slot: one further per gap the pulse moves
        uint16_t rise_at = 0;
        bool shared = false;
        if (end != fall) {
            const uint16_t last = end[-1].at();
            while (t != last && t < (uint16_t)(last + kMinGapCounts)) {
                t = (uint16_t)(t + kMinGapCounts);
                rise_at = (uint16_t)(rise_at + kMinGapCounts);
                ++slot;
            }
            shared = t == last;
        }
        if (shared) add_toggles(end[-1], m);  // shares the last fall's write
        else {
            *end++ = edge_at(t, m);
            ++n_edges;
        }
        if (slot == rises) {
            *rises++ = edge_at(rise_at, m);
            ++n_edges;
        } else {
            add_toggles(*slot, m);
        }
    }
    for (const ServoEdge* p = fall; p != end;) *rises++ = *p++;  // down: never overtakes the source
    out.edges = n_edges;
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
    while (b == a || (uint8_t)(b + 1) == r) ++b;
    build(width_us_, g_schedule[b]);
    dirty_ = false;
    compiler_barrier();         // the schedule is whole before it is offered
    ready_ = (uint8_t)(b + 1);  // single byte store: the handler sees all or nothing
}

uint8_t ServoFrame::take_tick() {
    if (!tick_pending_) return 0;
    uint8_t t;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {  // a frame-start flag raised between read and clear is not lost
        t = tick_pending_;
        tick_pending_ = 0;
    }
    return t;
}

// Out of line: the handler raises a tick in two places, neither next to a pin edge.
__attribute__((noinline)) void ServoFrame::raise_tick(uint8_t flag) {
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
        {
            const uint8_t r = ready_;  // read once: only publish() sets it, never while this runs
            if (r != kNoSchedule) {
                active_ = (uint8_t)(r - 1);
                ready_ = kNoSchedule;
            }
        }
        i_ = 0;
        phase_ = 2;
        break;
    case 2: break;
    default:
        raise_tick(kTickMidFrame);  // half frame
        phase_ = 0;
        OCR1A = (uint16_t)(base_ + kFrameCounts);
        return;
    }
    // Walked with a pointer (and its index alongside, for the next wake-up): indexing the
    // schedule anew per edge would cost a multiply per access.
    const ServoSchedule& s = g_schedule[active_];
    const uint16_t t0 = (uint16_t)(base_ + kRiseCounts);
    uint8_t i = i_;
    const ServoEdge* e = s.edge + i;
    const uint8_t n = s.edges;
    while (i < n) {
        // Spin onto the exact count; stay for the next edge only if it is too close to leave
        // (kMinGapCounts keeps distinct edges apart, so this is rare).
        // Both masks unpacked before the wait: after it, only the two port writes.
        const uint8_t d = e->toggle_d, b = e->toggle_b();
        wait_until((uint16_t)(t0 + e->at()));
        PORTD ^= d;
        PORTB ^= b;
        ++i;
        ++e;
        if (i >= n) break;
        uint16_t wake = (uint16_t)(t0 + e->at() - kWakeLead);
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

ISR(TIMER1_COMPA_vect) {
    gl::avr::ServoFrame* f = &gl::avr::servo_frame();
    __asm__("" : "+e"(f));
    f->on_compare();
}
