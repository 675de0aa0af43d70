#include "report/analysis.h"
#include <algorithm>
#include <map>
#include <stdexcept>
#include "config/session_file.h"

namespace gl::report {

const GaitStats* SessionAnalysis::find_gait(int gait) const {
    for (const auto& g : gaits)
        if (g.gait.gait == gait) return &g;
    return nullptr;
}

std::vector<const GaitStats*> SessionAnalysis::ranking(int n) const {
    std::vector<const GaitStats*> out;
    for (const auto& g : gaits)
        if (g.scored) out.push_back(&g);
    std::stable_sort(out.begin(), out.end(),
                     [](const GaitStats* a, const GaitStats* b) { return a->score > b->score; });
    if (n > 0 && static_cast<int>(out.size()) > n) out.resize(static_cast<std::size_t>(n));
    return out;
}

std::vector<int> trajectory_generations(int generations) {
    std::vector<int> out;
    if (generations <= 0) return out;
    for (int g : {1, 4, 10, 15})
        if (g <= generations) out.push_back(g);
    if (generations > 15) out.back() = generations;
    for (int g = generations; g >= 1 && out.size() < 4; --g)
        if (std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
    std::sort(out.begin(), out.end());
    return out;
}

SessionAnalysis analyse_session(const trainer::Journal& journal) {
    SessionAnalysis a;
    a.journal_path = journal.path();
    a.session_text = journal.session_text();
    a.session_source = journal.session_source();
    a.config = config::load_session_text(a.session_text, a.session_source.empty() ? a.journal_path : a.session_source);
    a.generations_planned = journal.planned_generations();
    const int repeats = a.config.trial.repeats;

    std::map<int, std::size_t> index;  // gait -> position in a.gaits
    for (const auto& g : journal.gaits()) {
        index[g.gait] = a.gaits.size();
        GaitStats s;
        s.gait = g;
        a.gaits.push_back(std::move(s));
    }

    const auto trials = journal.trials();
    std::map<std::string, InvalidReason> reasons;
    double best = 0;
    bool have_best = false;
    for (const auto& t : trials) {
        ++a.attempts;
        auto it = index.find(t.label.gait);
        if (it == index.end())
            throw std::runtime_error(a.journal_path + ": trial " + std::to_string(t.id) + " names unknown gait " +
                                     std::to_string(t.label.gait));
        GaitStats& g = a.gaits[it->second];
        ++g.attempts;
        if (!t.valid) {
            ++a.invalid_trials;
            std::string cat = t.reason.substr(0, t.reason.find(':'));
            if (cat.empty()) cat = "(no reason)";
            auto& r = reasons[cat];
            r.category = cat;
            r.example = t.reason;
            ++r.count;
            continue;
        }
        ++a.valid_trials;
        // Running sums; turned into means below.
        g.score += t.score;
        g.v_mm_s += t.v_mm_s;
        g.d_mm += t.d_mm;
        g.lpath_mm += t.lpath_mm;
        g.w_mj += t.w_mj;
        g.valid_trial_ids.push_back(t.id);
        ++g.valid_repeats;
        if (g.valid_repeats == repeats) {  // the gait's score is known from this attempt on
            double s = g.score / repeats;
            if (!have_best || s > best) {
                have_best = true;
                best = s;
                a.best_vs_trials.push_back({a.attempts, a.valid_trials, s, g.gait.gait});
            }
        }
    }
    for (auto& g : a.gaits) {
        if (g.valid_repeats > 0) {
            const double n = g.valid_repeats;
            g.score /= n;
            g.v_mm_s /= n;
            g.d_mm /= n;
            g.lpath_mm /= n;
            g.w_mj /= n;
        }
        g.scored = g.valid_repeats >= repeats;
    }

    int last_gen = a.generations_planned;
    for (const auto& g : a.gaits) last_gen = std::max(last_gen, g.gait.generation);
    std::optional<int> so_far;
    double so_far_score = 0;
    for (int gen = 1; gen <= last_gen; ++gen) {
        GenerationStats st;
        st.generation = gen;
        double sum = 0;
        for (const auto& g : a.gaits) {
            if (g.gait.generation != gen) continue;
            ++st.planned;
            if (!g.scored) continue;
            ++st.scored;
            sum += g.score;
            if (!st.best_gait || g.score > st.best) {
                st.best_gait = g.gait.gait;
                st.best = g.score;
            }
        }
        if (st.scored > 0) st.mean = sum / st.scored;
        if (st.best_gait && (!so_far || st.best > so_far_score)) {
            so_far = st.best_gait;
            so_far_score = st.best;
        }
        st.best_so_far_gait = so_far;
        st.best_so_far = so_far_score;
        a.generations.push_back(st);
    }
    a.best_gait = so_far;

    for (auto& [k, r] : reasons) a.invalid_by_reason.push_back(r);
    std::stable_sort(a.invalid_by_reason.begin(), a.invalid_by_reason.end(),
                     [](const InvalidReason& x, const InvalidReason& y) { return x.count > y.count; });

    a.complete = a.generations_planned >= a.config.ga.generations && !a.gaits.empty() &&
                 std::all_of(a.gaits.begin(), a.gaits.end(), [](const GaitStats& g) { return g.scored; });
    return a;
}

}  // namespace gl::report
