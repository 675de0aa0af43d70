// The hand-made initial gaits of spec §7 (walk, rack, amble, canter, trot, gallop) and the
// paper's two final gaits (paper-active, paper-passive), as 12-gene vectors in spec §3 order.
// Values and the reasoning behind each are documented in docs/spec-readings.md.
#pragma once
#include <array>
#include <span>
#include <string_view>
#include "config/gene_layout.h"

namespace gl::config {

struct NamedGait {
    std::string_view name;
    std::array<double, kGeneCount> genes;  // T_ms, phi1, psi1, ..., phib, psib, L_mm
    std::string_view description;
};

std::span<const NamedGait> named_gaits();
// nullptr when no gait has that name.
const NamedGait* find_named_gait(std::string_view name);

}  // namespace gl::config
