// The numbers of a session's report, computed from its journal alone (no plotting here, so the
// tests can check them): per-gait mean score / speed / energy over its valid repeats, per
// generation the best and mean gait score and the best score so far (the paper's Figs. 7-8),
// the best score against the number of trial attempts, and invalid attempts by reason.
// A gait counts as scored when all `repeats` of its repeats are valid (as the GA's archive
// sees it, trainer::scored_gaits); partial sessions simply have fewer scored gaits.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>
#include "config/session_config.h"
#include "trainer/journal.h"

namespace gl::report {

struct GaitStats {
    trainer::JournalGait gait;
    bool scored = false;  // all repeats valid
    int valid_repeats = 0, attempts = 0;
    double score = 0;                                     // mean over valid repeats (the GA's score when scored)
    double v_mm_s = 0, d_mm = 0, lpath_mm = 0, w_mj = 0;  // means over valid repeats
    std::vector<int64_t> valid_trial_ids;                 // journal ids of its valid repeats (their tracks)
};

struct GenerationStats {
    int generation = 0;
    int planned = 0, scored = 0;
    std::optional<int> best_gait;         // best scored gait of this generation
    double best = 0, mean = 0;            // over this generation's scored gaits
    std::optional<int> best_so_far_gait;  // best scored gait of generations 1..this
    double best_so_far = 0;
};

struct TrialCurvePoint {
    int attempts = 0;      // journaled attempts so far (valid and invalid)
    int valid_trials = 0;  // valid attempts so far
    double best = 0;       // best scored gait so far
    int best_gait = 0;
};

struct InvalidReason {
    std::string category;  // reason text before the first ':' ("tracking lost")
    int count = 0;
    std::string example;  // one full reason text
};

struct SessionAnalysis {
    config::SessionConfig config;
    std::string session_text, session_source, journal_path;
    int generations_planned = 0;
    int attempts = 0, valid_trials = 0, invalid_trials = 0;
    bool complete = false;                         // every configured generation planned and every gait scored
    std::vector<GaitStats> gaits;                  // gait order
    std::vector<GenerationStats> generations;      // 1..generations_planned
    std::vector<TrialCurvePoint> best_vs_trials;   // one point each time the best improved
    std::vector<InvalidReason> invalid_by_reason;  // most frequent first
    std::optional<int> best_gait;                  // overall best scored gait

    const GaitStats* find_gait(int gait) const;  // nullptr if unknown
    // Scored gaits, best first (ties: earlier gait), at most n (n <= 0: all).
    std::vector<const GaitStats*> ranking(int n) const;
};

SessionAnalysis analyse_session(const trainer::Journal& journal);

// Which generations get a trajectory panel (the paper's Fig. 6: 1, 4, 10, 15): those of
// {1, 4, 10, 15} that exist, topped up with the last generations up to four panels; a longer
// session shows its last generation instead of 15.
std::vector<int> trajectory_generations(int generations);

}  // namespace gl::report
