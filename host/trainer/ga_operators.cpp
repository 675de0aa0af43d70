#include "trainer/ga_operators.h"
#include <algorithm>
#include <cmath>
#include <vector>

namespace gl::trainer {

using config::is_phase;

Genes constrain(Genes g, const config::SearchSpace& s) {
    for (std::size_t i = 0; i < kGeneCount; ++i) {
        if (s.frozen[i]) {
            g[i] = *s.frozen[i];
            continue;
        }
        const double lo = s.lower[i], hi = s.upper[i];
        if (is_phase(i) && hi > lo) {
            double span = hi - lo;
            double x = std::fmod(g[i] - lo, span);
            if (x < 0) x += span;
            g[i] = lo + x;
            if (g[i] >= 1.0) g[i] = 0.0;  // [0, 1) on the firmware side even when UB = 1
        } else {
            g[i] = std::clamp(g[i], lo, hi);
        }
    }
    return g;
}

Genes random_gait(const config::SearchSpace& s, Rng& rng) {
    Genes g;
    for (std::size_t i = 0; i < kGeneCount; ++i) {
        if (s.frozen[i]) g[i] = *s.frozen[i];
        else g[i] = rng.uniform(s.lower[i], s.upper[i]);
    }
    return constrain(g, s);
}

Genes mutate(const Genes& best, const config::SearchSpace& s, double rho, double p, Rng& rng) {
    Genes g = best;
    std::vector<std::size_t> free;
    bool changed = false;
    auto step = [&](std::size_t i) { g[i] += rho * (s.upper[i] - s.lower[i]) * (2.0 * rng.uniform01() - 1.0); };
    for (std::size_t i = 0; i < kGeneCount; ++i) {
        if (s.frozen[i]) continue;
        free.push_back(i);
        if (rng.uniform01() < p) {
            step(i);
            changed = true;
        }
    }
    if (!changed && !free.empty()) step(free[rng.index(free.size())]);
    return constrain(g, s);
}

double pairing_alpha(double score_best, double score_other) {
    const double sum = score_best + score_other;
    if (!(sum > 0)) return 0.5;
    return score_best / sum;
}

Genes pair(const Genes& best, double score_best, const Genes& other, double score_other, const config::SearchSpace& s,
           Rng& rng) {
    const double alpha = pairing_alpha(score_best, score_other);
    Genes g;
    for (std::size_t i = 0; i < kGeneCount; ++i) {
        if (s.frozen[i]) continue;
        g[i] = rng.uniform01() < alpha ? best[i] : other[i];
    }
    return constrain(g, s);
}

}  // namespace gl::trainer
