// SPEC 3 timing, Stanford-Pupper style: pure functions of the time and the gait, no state, so
// the firmware, the emulator and the host's twin compute the same pose for the same t.
#pragma once
#include <stdint.h>
#include "core/types.h"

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

}  // namespace gl
