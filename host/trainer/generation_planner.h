// Builds one generation's gaits (spec §7) from the archive and the RNG: generation 1 is the
// named initial gaits plus random ones; every later generation is random, then mutation of
// the archive's best, then pairing of the best with a random other archive member. Each planned
// gait records the operator that made it and its parents (session-wide gait indices).
#pragma once
#include <string>
#include <string_view>
#include <vector>
#include "config/session_config.h"
#include "trainer/genes.h"
#include "trainer/rng.h"

namespace gl::trainer {

enum class Operator { named, random, mutation, pairing };
std::string_view to_string(Operator op);
Operator operator_from_string(std::string_view s);  // throws std::invalid_argument

struct PlannedGait {
    Genes genes;
    Operator op = Operator::random;
    std::vector<int> parents;  // gait indices; empty for named and random gaits
    std::string name;          // the named gait's name, else empty
};

// A scored gait as the archive sees it.
struct ScoredGait {
    int gait = 0;  // session-wide index
    Genes genes;
    double score = 0;
};

// The best `size` gaits, best first; ties go to the earlier gait (deterministic).
std::vector<ScoredGait> best_archive(std::vector<ScoredGait> scored, int size);

// generation is 1-based. For generation > 1 the archive must not be empty.
std::vector<PlannedGait> plan_generation(int generation, const config::SessionConfig& cfg,
                                         const std::vector<ScoredGait>& archive, Rng& rng);

}  // namespace gl::trainer
