#include "trainer/generation_planner.h"
#include <algorithm>
#include <stdexcept>
#include "trainer/ga_operators.h"

namespace gl::trainer {

std::string_view to_string(Operator op) {
    switch (op) {
    case Operator::named: return "named";
    case Operator::random: return "random";
    case Operator::mutation: return "mutation";
    case Operator::pairing: return "pairing";
    }
    return "?";
}

Operator operator_from_string(std::string_view s) {
    for (Operator op : {Operator::named, Operator::random, Operator::mutation, Operator::pairing})
        if (to_string(op) == s) return op;
    throw std::invalid_argument("unknown GA operator '" + std::string(s) + "'");
}

std::vector<ScoredGait> best_archive(std::vector<ScoredGait> scored, int size) {
    std::stable_sort(scored.begin(), scored.end(), [](const ScoredGait& a, const ScoredGait& b) {
        if (a.score != b.score) return a.score > b.score;
        return a.gait < b.gait;
    });
    if (static_cast<int>(scored.size()) > size) scored.resize(static_cast<std::size_t>(size));
    return scored;
}

std::vector<PlannedGait> plan_generation(int generation, const config::SessionConfig& cfg,
                                         const std::vector<ScoredGait>& archive, Rng& rng) {
    const auto& space = cfg.space;
    const auto& ga = cfg.ga;
    std::vector<PlannedGait> out;
    if (generation < 1) throw std::invalid_argument("generation numbers start at 1");
    if (generation == 1) {
        for (const auto& name : ga.initial_gaits)
            out.push_back({constrain(named_gait(name), space), Operator::named, {}, name});
        for (int i = 0; i < ga.first_random; ++i) out.push_back({random_gait(space, rng), Operator::random, {}, {}});
        return out;
    }
    if (archive.empty()) throw std::logic_error("plan_generation: empty archive after generation 1");
    const ScoredGait& best = archive.front();
    for (int i = 0; i < ga.random_per_generation; ++i)
        out.push_back({random_gait(space, rng), Operator::random, {}, {}});
    for (int i = 0; i < ga.mutation_per_generation; ++i)
        out.push_back(
            {mutate(best.genes, space, ga.rho, ga.mutation_probability, rng), Operator::mutation, {best.gait}, {}});
    for (int i = 0; i < ga.pairing_per_generation; ++i) {
        // G_rand: a random archive member other than G_best (G_best itself if it is alone).
        const ScoredGait& other = archive.size() > 1 ? archive[1 + rng.index(archive.size() - 1)] : archive.front();
        out.push_back({pair(best.genes, best.score, other.genes, other.score, space, rng),
                       Operator::pairing,
                       {best.gait, other.gait},
                       {}});
    }
    return out;
}

}  // namespace gl::trainer
