// The 12-gene layout of spec §3 shared by the session file (bounds, frozen genes) and the
// trainer (gait vectors, GA operators): one index order everywhere,
// T, phi1, psi1, phi2, psi2, phi3, psi3, phi4, psi4, phib, psib, L.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace gl::config {

constexpr std::size_t kGeneCount = 12;

// Index of each gene in the 12-vector (spec §3 order; leg 1 = LH, 2 = LF, 3 = RH, 4 = RF).
enum GeneIndex : std::size_t {
    kT = 0,
    kPhi1 = 1,
    kPsi1 = 2,
    kPhi2 = 3,
    kPsi2 = 4,
    kPhi3 = 5,
    kPsi3 = 6,
    kPhi4 = 7,
    kPsi4 = 8,
    kPhiB = 9,
    kPsiB = 10,
    kL = 11,
};

// Names as they appear in files and CSV headers.
constexpr std::array<std::string_view, kGeneCount> kGeneNames = {"T_ms", "phi1", "psi1", "phi2", "psi2", "phi3",
                                                                 "psi3", "phi4", "psi4", "phib", "psib", "L_mm"};

// Index of phase phi of limb i (0..3 legs, 4 = back) and of its duty psi.
constexpr std::size_t phase_index(std::size_t limb) { return 1 + 2 * limb; }
constexpr std::size_t duty_index(std::size_t limb) { return 2 + 2 * limb; }

// Phases live on a circle: operators wrap them into [0, 1) instead of clamping.
constexpr bool is_phase(std::size_t gene) { return gene >= 1 && gene <= 9 && gene % 2 == 1; }

// Gene index for a name ("T_ms", "phi1", ...), or nullopt. "T" and "L" are accepted as aliases.
inline std::optional<std::size_t> gene_index(std::string_view name) {
    for (std::size_t i = 0; i < kGeneCount; ++i)
        if (kGeneNames[i] == name) return i;
    if (name == "T") return kT;
    if (name == "L") return kL;
    return std::nullopt;
}

}  // namespace gl::config
