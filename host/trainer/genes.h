// The canonical host representation of a gait: the 12-vector of spec §3 in gene order
// (T_ms, phi1, psi1, ..., phi4, psi4, phib, psib, L_mm), with named accessors. GA operators
// work per gene on the vector; the firmware's gl::Gait is a conversion away.
#pragma once
#include <array>
#include <string>
#include <string_view>
#include "config/gene_layout.h"
#include "core/types.h"

namespace gl::trainer {

using config::kGeneCount;

struct Genes {
    std::array<double, kGeneCount> v{};

    double& operator[](std::size_t i) { return v[i]; }
    double operator[](std::size_t i) const { return v[i]; }

    double T_ms() const { return v[config::kT]; }
    double L_mm() const { return v[config::kL]; }
    // limb 0..3 = legs LH, LF, RH, RF (spec §1 order); 4 = back
    double phase(std::size_t limb) const { return v[config::phase_index(limb)]; }
    double duty(std::size_t limb) const { return v[config::duty_index(limb)]; }

    bool operator==(const Genes&) const = default;
};

// A named gait (walk, rack, amble, canter, trot, gallop, paper-active, paper-passive), or throws
// std::invalid_argument listing the known names.
Genes named_gait(std::string_view name);

// Parses `--gait` text: either a gait name or 12 comma-separated numbers
// T_ms,phi1,psi1,phi2,psi2,phi3,psi3,phi4,psi4,phib,psib,L_mm. Checks spec §3 validity ranges
// (T in [100, 5000], phi in [0, 1), psi in [0, 1], L in [0, 60], finite); errors name the gene.
Genes parse_gene_string(std::string_view text);

// Throws std::invalid_argument naming the first gene outside the spec §3 validity ranges.
void check_validity(const Genes& g);

// "790,0.58,0.56,..." in plain notation (parse_gene_string reads it back exactly enough).
std::string format_genes(const Genes& g);

// The firmware's view (float fields).
Gait to_firmware_gait(const Genes& g);

}  // namespace gl::trainer
