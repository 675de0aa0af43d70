// The GA operators of spec §7, per gene on the 12-vector. Phases wrap inside their bounds,
// every other gene is clamped to [LB, UB]; frozen genes keep their frozen value whatever the
// operator (so a passive-back session never moves phib/psib).
#pragma once
#include "config/session_config.h"
#include "trainer/genes.h"
#include "trainer/rng.h"

namespace gl::trainer {

// Forces frozen genes, wraps phases into [LB, UB) and clamps the rest into [LB, UB].
Genes constrain(Genes g, const config::SearchSpace& space);

// Uniform within [LB, UB] per free gene.
Genes random_gait(const config::SearchSpace& space, Rng& rng);

// Eq. (2): each free gene changes with probability p by rho*(UB - LB)*u, u uniform in [-1, 1].
// If no gene was picked, one free gene is chosen at random and changed (a child identical to
// its parent would waste a trial; docs/spec-readings.md).
Genes mutate(const Genes& best, const config::SearchSpace& space, double rho, double p, Rng& rng);

// Eq. (3): alpha = S_best / (S_best + S_rand) (0.5 when both are 0); each free gene comes from
// `best` with probability alpha, else from `other`.
double pairing_alpha(double score_best, double score_other);
Genes pair(const Genes& best, double score_best, const Genes& other, double score_other,
           const config::SearchSpace& space, Rng& rng);

}  // namespace gl::trainer
