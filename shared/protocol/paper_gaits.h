// spec §3: the paper's two final gaits in wire units (GaitWire: T in ms, phases and duties in
// 1/10000 of T, stride in 0.01 mm), for every test and bench that drives a firmware directly.
// The same gaits as genes are the named gaits "paper-active" / "paper-passive"
// (host/config/named_gaits.cpp); tests/trainer checks that the two agree.
#pragma once
#include "protocol/messages.h"

namespace gl {
namespace proto {

namespace detail {
inline GaitWire gait_wire(uint16_t period_ms, const uint16_t (&phase)[5], const uint16_t (&duty)[5],
                          uint16_t stride_cmm) {
    GaitWire g{};
    g.period_ms = period_ms;
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = phase[i];
        g.duty[i] = duty[i];
    }
    g.stride_cmm = stride_cmm;
    return g;
}
}  // namespace detail

// T = 790 ms, (phi, psi) = (.58,.56) (.13,.30) (.13,.43) (.20,.52), back (.08,.50), L = 35 mm.
inline GaitWire paper_active_gait_wire() {
    return detail::gait_wire(790, {5800, 1300, 1300, 2000, 800}, {5600, 3000, 4300, 5200, 5000}, 3500);
}

// T = 950 ms, (.61,.46) (.31,.42) (.11,.00) (.26,.96), back (0, 0), L = 35 mm.
inline GaitWire paper_passive_gait_wire() {
    return detail::gait_wire(950, {6100, 3100, 1100, 2600, 0}, {4600, 4200, 0, 9600, 0}, 3500);
}

}  // namespace proto
}  // namespace gl
