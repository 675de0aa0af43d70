#include "config/named_gaits.h"

namespace gl::config {
namespace {
// Footfall phases per leg in spec §1 order (LH, LF, RH, RF) follow the spec §7 table; the duty
// factor is the middle of the table's range, clipped to the search bounds [0.15, 0.95]; T grows
// with the duty (slow gaits have long cycles); the back bends once per cycle, in phase with the
// hind legs' push (phib = 0, psib = 0.5) except for the walk, which keeps it short. L = 35 mm,
// the nominal stride. All values lie inside the default search bounds.
constexpr NamedGait kGaits[] = {
    //            T     phi1 psi1  phi2  psi2  phi3 psi3  phi4  psi4  phib psib  L
    {"walk", {{1200, 0.0, 0.70, 0.25, 0.70, 0.5, 0.70, 0.75, 0.70, 0.0, 0.25, 35}}, "lateral-sequence walk, duty 0.7"},
    {"rack",
     {{800, 0.0, 0.40, 0.20, 0.40, 0.5, 0.40, 0.70, 0.40, 0.0, 0.50, 35}},
     "rack (single-foot): lateral couplets closer than the walk, duty 0.4"},
    {"amble",
     {{900, 0.0, 0.50, 0.25, 0.50, 0.5, 0.50, 0.75, 0.50, 0.0, 0.50, 35}},
     "amble: evenly spaced four-beat, duty 0.5"},
    {"canter", {{700, 0.0, 0.40, 0.30, 0.40, 0.3, 0.40, 0.55, 0.40, 0.0, 0.50, 35}}, "right-lead canter, duty 0.4"},
    {"trot",
     {{600, 0.0, 0.45, 0.50, 0.45, 0.5, 0.45, 0.00, 0.45, 0.0, 0.50, 35}},
     "trot: diagonal pairs LH+RF and LF+RH, duty 0.45"},
    {"gallop", {{500, 0.0, 0.30, 0.50, 0.30, 0.1, 0.30, 0.60, 0.30, 0.0, 0.50, 35}}, "transverse gallop, duty 0.3"},
    // spec §3: the paper's final gaits (percent, T in centiseconds), L = nominal 35 mm.
    {"paper-active",
     {{790, 0.58, 0.56, 0.13, 0.30, 0.13, 0.43, 0.20, 0.52, 0.08, 0.50, 35}},
     "the paper's best active-back gait"},
    {"paper-passive",
     {{950, 0.61, 0.46, 0.31, 0.42, 0.11, 0.00, 0.26, 0.96, 0.00, 0.00, 35}},
     "the paper's best passive-back gait (psi3 = 0, outside the search bounds, played as printed)"},
};
}  // namespace

std::span<const NamedGait> named_gaits() { return kGaits; }

const NamedGait* find_named_gait(std::string_view name) {
    for (const auto& g : kGaits)
        if (g.name == name) return &g;
    return nullptr;
}

}  // namespace gl::config
