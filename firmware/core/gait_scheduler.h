// spec §3 timing, Stanford-Pupper style: pure functions of the time and the gait, no state, so
// the firmware, the emulator and the host's twin compute the same pose for the same t.
#pragma once
#include <stdint.h>
#include "core/types.h"
#include "protocol/messages.h"

namespace gl {

struct PhaseState {
    bool stance;     // foot on the ground
    float progress;  // in [0, 1): fraction of the current stance (or swing) already elapsed
};

// Leg i (0..3) at time t: p = frac(t/T - phi_i); stance while p < psi_i with progress p/psi_i,
// else swing with progress (p - psi_i)/(1 - psi_i). psi = 0: never in stance (progress = p);
// psi = 1: always in stance. Any finite t works (negative, or hours into a run): t is reduced
// modulo T exactly before dividing, so precision does not decay with t.
PhaseState leg_phase(const Gait& g, uint8_t leg, float t_ms);

// Back bend (radians) at time t: A_b sin^2(pi s) while q = frac(t/T - phi_b) < psi_b, with
// s = q/psi_b, else 0 (flat). psi_b = 0: always flat. A_b = path.back_amplitude_deg.
float back_bend_rad(const Gait& g, const FootPathConfig& path, float t_ms);

// Phase of the cycle at time t shifted by phi, in [0, 1): frac(t/T - phi). Exposed for the
// tests and for anyone who needs the raw phase.
float cycle_phase(float period_ms, float phase_offset, float t_ms);

// ---- Integer form for the control tick (no float arithmetic per tick) ------------------------
// The gait prepared once (prepare_gait_q, at trial start) from its wire record: times in
// microseconds, fractions of the cycle in Q16 (1/65536). Against the float functions above for
// the same genes: the cycle phase truncated to 1/65536 and phi/psi rounded from 1/10000 to
// 1/65536, so a phase differs by less than 2^-15 of the cycle.
struct GaitQ {
    uint32_t period_us;     // T (100000 .. 5000000)
    uint16_t phase_q16[5];  // phi_i * 65536, rounded, mod 65536
    uint32_t duty_q16[5];   // psi_i * 65536, rounded (0 .. 65536)
};

// False (out untouched) when T is outside [100, 5000] ms or a phase/duty outside the validity
// ranges: the validator has already refused such a gait.
bool prepare_gait_q(const proto::GaitWire& g, GaitQ& out);

// 1/10000 (the wire's phase and duty unit) -> Q16, rounded: 0..10000 -> 0..65536.
uint32_t ten_thousandths_to_q16(uint16_t v);

// Time since the trial start t_us -> cycle phase floor(frac(t/T) 65536) and the number of
// completed cycles (saturated at 65535). One 32-bit division and a 16-step fraction loop.
uint16_t cycle_q16(const GaitQ& q, uint32_t t_us, uint16_t& cycles_done);

struct PhaseQ {
    bool stance;
    uint16_t progress_q16;  // fraction of the stance (swing) elapsed, [0, 65536), truncated
};

// leg_phase at the cycle phase cyc (index 0..3 legs, 4 = the back's q/psi_b as stance).
PhaseQ leg_phase_q(const GaitQ& q, uint8_t index, uint16_t cyc_q16);

// sin^2(pi s) for s = u / 65536 in [0, 1], Q16 (0 .. 65536): a 33-entry table over an eighth
// period (mirrored for the next), linearly interpolated; within 2e-4 of the exact value.
uint32_t sin2_pi_q16(uint16_t u);

// floor(r 65536 / d) for r < d < 2^31 (16 steps of shift and subtract).
uint16_t fraction_q16(uint32_t r, uint32_t d);
// The same for r < d <= 65536 in 16-bit steps (half the AVR's cycles): the leg phases.
uint16_t fraction16_q16(uint16_t r, uint32_t d);

// back_bend_rad in Q16 rad from the prepared gait and the amplitude (Q16 rad).
int32_t back_bend_q16(const GaitQ& q, uint32_t amplitude_q16, uint16_t cyc_q16);

}  // namespace gl
