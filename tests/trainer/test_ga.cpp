#include <doctest/doctest.h>
#include <cmath>
#include "config/session_config.h"
#include "trainer/ga_operators.h"
#include "trainer/generation_planner.h"

using namespace gl::trainer;
using gl::config::SearchSpace;
using gl::config::SessionConfig;

namespace {
bool inside(const Genes& g, const SearchSpace& s) {
    for (std::size_t i = 0; i < kGeneCount; ++i) {
        if (s.frozen[i]) {
            if (g[i] != *s.frozen[i]) return false;
            continue;
        }
        if (g[i] < s.lower[i] || g[i] > s.upper[i]) return false;
        if (gl::config::is_phase(i) && g[i] >= 1.0) return false;
    }
    return true;
}
// Distance on the phase circle.
double circ(double a, double b) {
    double d = std::fabs(a - b);
    return std::min(d, 1.0 - d);
}
}  // namespace

TEST_CASE("random gaits are uniform within the bounds") {
    SearchSpace s;
    Rng rng(3);
    double sum_T = 0, min_T = 1e9, max_T = 0;
    for (int i = 0; i < 2000; ++i) {
        Genes g = random_gait(s, rng);
        REQUIRE(inside(g, s));
        sum_T += g.T_ms();
        min_T = std::min(min_T, g.T_ms());
        max_T = std::max(max_T, g.T_ms());
    }
    CHECK(sum_T / 2000 == doctest::Approx(1150).epsilon(0.03));  // middle of [300, 2000]
    CHECK(min_T < 350);
    CHECK(max_T > 1950);
}

TEST_CASE("mutation: step within rho*(UB-LB), per-gene probability, frozen genes kept") {
    SearchSpace s;
    s.frozen[gl::config::kPhiB] = 0.0;
    s.frozen[gl::config::kPsiB] = 0.0;
    Genes best = constrain(named_gait("trot"), s);
    Rng rng(11);
    const double rho = 0.2, p = 0.3;
    int changed = 0, total = 0;
    for (int n = 0; n < 3000; ++n) {
        Genes c = mutate(best, s, rho, p, rng);
        REQUIRE(inside(c, s));
        CHECK(c[gl::config::kPhiB] == 0.0);
        CHECK(c[gl::config::kPsiB] == 0.0);
        for (std::size_t i = 0; i < kGeneCount; ++i) {
            if (s.frozen[i]) continue;
            double step = gl::config::is_phase(i) ? circ(c[i], best[i]) : std::fabs(c[i] - best[i]);
            CHECK(step <= rho * (s.upper[i] - s.lower[i]) + 1e-12);
            ++total;
            if (c[i] != best[i]) ++changed;
        }
    }
    // 10 free genes at p = 0.3 (+ the forced change when none was picked: 0.7^10 = 2.8 %).
    CHECK(static_cast<double>(changed) / total == doctest::Approx(0.3 + 0.028 / 10).epsilon(0.06));
}

TEST_CASE("mutation clamps at the bounds and wraps phases") {
    SearchSpace s;
    Genes edge = constrain(named_gait("walk"), s);
    edge[gl::config::kT] = 2000;
    edge[gl::config::kPhi2] = 0.99;
    Rng rng(5);
    bool wrapped = false;
    for (int n = 0; n < 500; ++n) {
        Genes c = mutate(edge, s, 0.2, 1.0, rng);
        CHECK(c.T_ms() <= 2000);
        CHECK(c.phase(1) < 1.0);
        if (c.phase(1) < 0.2) wrapped = true;  // went past 1.0 and came round
    }
    CHECK(wrapped);
    Genes over = edge;
    over[gl::config::kPhi1] = 1.25;
    over[gl::config::kPsi1] = 1.2;
    Genes c = constrain(over, s);
    CHECK(c.phase(0) == doctest::Approx(0.25));
    CHECK(c.duty(0) == 0.95);
}

TEST_CASE("pairing takes each gene from one parent, from the best with weight alpha") {
    SearchSpace s;
    Genes a = constrain(named_gait("walk"), s), b = constrain(named_gait("gallop"), s);
    CHECK(pairing_alpha(3, 1) == 0.75);
    CHECK(pairing_alpha(0, 0) == 0.5);
    Rng rng(9);
    int from_a = 0, decided = 0;
    for (int n = 0; n < 2000; ++n) {
        Genes c = pair(a, 3.0, b, 1.0, s, rng);
        for (std::size_t i = 0; i < kGeneCount; ++i) {
            REQUIRE((c[i] == a[i] || c[i] == b[i]));
            if (a[i] != b[i]) {
                ++decided;
                if (c[i] == a[i]) ++from_a;
            }
        }
    }
    CHECK(static_cast<double>(from_a) / decided == doctest::Approx(0.75).epsilon(0.03));
}

TEST_CASE("archive keeps the best, ties to the earlier gait") {
    std::vector<ScoredGait> all;
    for (int i = 1; i <= 10; ++i) all.push_back({i, Genes{}, static_cast<double>((i * 7) % 10)});
    all.push_back({11, Genes{}, 9.0});  // ties with gait 7 (7*7 % 10 = 9)
    auto top = best_archive(all, 6);
    REQUIRE(top.size() == 6);
    CHECK(top[0].gait == 7);
    CHECK(top[1].gait == 11);
    CHECK(top[0].score == 9);
    for (std::size_t i = 1; i < top.size(); ++i) CHECK(top[i - 1].score >= top[i].score);
    CHECK(top.back().score == 5);
}

TEST_CASE("generation composition: 6 named + 4 random, then 2 random / 4 mutation / 4 pairing") {
    SessionConfig cfg;
    Rng rng(cfg.ga.seed);
    auto g1 = plan_generation(1, cfg, {}, rng);
    REQUIRE(g1.size() == 10);
    for (int i = 0; i < 6; ++i) {
        CHECK(g1[i].op == Operator::named);
        CHECK(g1[i].name == cfg.ga.initial_gaits[i]);
        CHECK(g1[i].genes == named_gait(cfg.ga.initial_gaits[i]));  // inside the default bounds as printed
    }
    for (int i = 6; i < 10; ++i) CHECK(g1[i].op == Operator::random);

    std::vector<ScoredGait> archive = {{4, g1[3].genes, 5.0}, {2, g1[1].genes, 3.0}, {9, g1[8].genes, 1.0}};
    auto g2 = plan_generation(2, cfg, archive, rng);
    REQUIRE(g2.size() == 10);
    int random = 0, mutation = 0, pairing = 0;
    for (const auto& p : g2) {
        CHECK(inside(p.genes, cfg.space));
        if (p.op == Operator::random) {
            ++random;
            CHECK(p.parents.empty());
        }
        if (p.op == Operator::mutation) {
            ++mutation;
            CHECK(p.parents == std::vector<int>{4});
        }
        if (p.op == Operator::pairing) {
            ++pairing;
            REQUIRE(p.parents.size() == 2);
            CHECK(p.parents[0] == 4);
            CHECK((p.parents[1] == 2 || p.parents[1] == 9));
        }
    }
    CHECK(random == 2);
    CHECK(mutation == 4);
    CHECK(pairing == 4);
}

TEST_CASE("frozen genes stay frozen in every operator, named gaits included") {
    SessionConfig cfg;
    cfg.space.frozen[gl::config::kPhiB] = 0.0;
    cfg.space.frozen[gl::config::kPsiB] = 0.0;
    cfg.space.frozen[gl::config::kL] = 30.0;
    Rng rng(1);
    std::vector<ScoredGait> archive;
    for (int gen = 1; gen <= 5; ++gen) {
        auto plan = plan_generation(gen, cfg, archive, rng);
        for (const auto& p : plan) {
            CHECK(p.genes.phase(4) == 0.0);
            CHECK(p.genes.duty(4) == 0.0);
            CHECK(p.genes.L_mm() == 30.0);
            archive.push_back({static_cast<int>(archive.size()) + 1, p.genes, p.genes.T_ms()});
        }
        archive = best_archive(archive, 6);
    }
}

TEST_CASE("planning is deterministic given seed and scores") {
    SessionConfig cfg;
    Rng a(cfg.ga.seed), b(cfg.ga.seed);
    auto p1 = plan_generation(1, cfg, {}, a), q1 = plan_generation(1, cfg, {}, b);
    std::vector<ScoredGait> arch = {{1, p1[0].genes, 2.0}, {7, p1[6].genes, 1.0}};
    auto p2 = plan_generation(2, cfg, arch, a), q2 = plan_generation(2, cfg, arch, b);
    for (std::size_t i = 0; i < p2.size(); ++i) CHECK(p2[i].genes == q2[i].genes);
    CHECK(a.state() == b.state());
}
