#include "trainer/session_runner.h"
#include <map>
#include <set>
#include "trainer/trial_runner.h"

namespace gl::trainer {

std::vector<ScoredGait> scored_gaits(const std::vector<JournalGait>& gaits, const std::vector<JournalTrial>& trials,
                                     int repeats) {
    std::map<int, std::pair<double, int>> sums;  // gait -> (sum, count) of valid repeats
    for (const auto& t : trials)
        if (t.valid) {
            auto& s = sums[t.label.gait];
            s.first += t.score;
            s.second += 1;
        }
    std::vector<ScoredGait> out;
    for (const auto& g : gaits) {
        auto it = sums.find(g.gait);
        if (it != sums.end() && it->second.second >= repeats)
            out.push_back({g.gait, g.genes, it->second.first / it->second.second});
    }
    return out;
}

SessionRunner::SessionRunner(const config::SessionConfig& cfg, TrialRobot& robot, vision::PoseStream& poses,
                             Journal& journal, ProgressReporter& progress)
    : cfg_(cfg), robot_(robot), poses_(poses), journal_(journal), progress_(progress) {}

namespace {
int gaits_in_generation(const config::SessionConfig& c, int generation) {
    if (generation == 1) return static_cast<int>(c.ga.initial_gaits.size()) + c.ga.first_random;
    return c.ga.random_per_generation + c.ga.mutation_per_generation + c.ga.pairing_per_generation;
}
}  // namespace

SessionSummary SessionRunner::run() {
    const int repeats = cfg_.trial.repeats;
    std::vector<JournalGait> gaits = journal_.gaits();
    std::vector<JournalTrial> trials = journal_.trials();
    std::set<std::pair<int, int>> scored_repeats;  // (gait, repeat) with a valid trial
    std::map<std::pair<int, int>, int> attempts;   // (gait, repeat) -> journaled attempts
    for (const auto& t : trials) {
        if (t.valid) scored_repeats.insert({t.label.gait, t.label.repeat});
        attempts[{t.label.gait, t.label.repeat}] += 1;
    }
    int total_attempts = static_cast<int>(trials.size());

    int trials_total = 0;
    for (int g = 1; g <= cfg_.ga.generations; ++g) trials_total += gaits_in_generation(cfg_, g) * repeats;

    SessionSummary summary;
    auto refresh_best = [&](Progress& p) {
        auto archive = best_archive(scored_gaits(gaits, trials, repeats), 1);
        p.have_best = !archive.empty();
        if (p.have_best) {
            p.best_score = archive.front().score;
            p.best_gait = archive.front().gait;
            summary.best_genes = archive.front().genes;
        }
    };

    TrialRunner runner(cfg_.trial, cfg_.fitness, robot_, poses_);
    int64_t frames_dropped = 0, frames_late = 0;  // this run's trials (the progress line)
    if (hooks_) runner.set_boundary(hooks_->boundary());
    auto finish = [&](SessionSummary& s) {
        if (hooks_) s.hooks = hooks_->counts();
    };
    for (int gen = 1; gen <= cfg_.ga.generations; ++gen) {
        if (gen > journal_.planned_generations()) {
            Rng rng(cfg_.ga.seed);
            if (gen > 1) {
                auto state = journal_.rng_state_after(gen - 1);
                if (!state)
                    throw JournalError(journal_.path() + ": generation " + std::to_string(gen - 1) + " missing");
                rng = Rng::from_state(*state);
            }
            auto archive = best_archive(scored_gaits(gaits, trials, repeats), cfg_.ga.archive_size);
            auto plan = plan_generation(gen, cfg_, archive, rng);
            std::vector<JournalGait> planned;
            planned.reserve(plan.size());
            int next = gaits.empty() ? 1 : gaits.back().gait + 1;
            for (auto& p : plan) planned.push_back({next++, gen, p.op, p.parents, p.name, p.genes});
            journal_.commit_generation(gen, planned, rng.state());
            gaits.insert(gaits.end(), planned.begin(), planned.end());
            progress_.generation_planned(gen, static_cast<int>(planned.size()));
        }
        std::vector<const JournalGait*> members;
        for (const auto& g : gaits)
            if (g.generation == gen) members.push_back(&g);

        for (std::size_t k = 0; k < members.size(); ++k) {
            const JournalGait& g = *members[k];
            for (int rep = 1; rep <= repeats; ++rep) {
                if (scored_repeats.contains({g.gait, rep})) continue;
                for (int retry = 0;; ++retry) {
                    auto stopped = [&] {
                        summary.gaits = static_cast<int>(gaits.size());
                        summary.valid_trials = static_cast<int>(scored_repeats.size());
                        Progress p;
                        refresh_best(p);
                        summary.best_gait = p.best_gait;
                        summary.best_score = p.best_score;
                        finish(summary);
                        return summary;
                    };
                    if (stop_.load()) return stopped();
                    FaultSupervisor* sup = supervisor_.load();
                    if (retry > cfg_.trial.max_retries && sup) {
                        sup->repeated_failures({gen, g.gait, rep, 0, 0}, retry, trials.back().reason);
                        retry = 0;
                    }
                    if (retry > cfg_.trial.max_retries)
                        throw SessionStalled("gait " + std::to_string(g.gait) + " repeat " + std::to_string(rep) +
                                             ": " + std::to_string(retry) +
                                             " invalid attempts in a row; fix the setup and resume (last: " +
                                             trials.back().reason + ")");
                    TrialLabel label{gen, g.gait, rep, attempts[{g.gait, rep}] + 1,
                                     cfg_.trial.alternate_direction && total_attempts % 2 == 1 ? -1 : 1};
                    Progress p{gen,
                               cfg_.ga.generations,
                               g.gait,
                               static_cast<int>(k) + 1,
                               static_cast<int>(members.size()),
                               rep,
                               repeats,
                               label.attempt,
                               static_cast<int>(scored_repeats.size()),
                               trials_total};
                    refresh_best(p);
                    if (sup) {
                        const int pauses = sup->status().pauses;
                        if (!sup->before_trial(p, label)) return stopped();
                        if (sup->status().pauses != pauses) retry = 0;  // the setup was fixed: a fresh count
                    }
                    // Homing and planning after the checks: the robot walks only on a working rig.
                    if (hooks_) {
                        const int walked = hooks_->counts().walks_moved;
                        label.direction = hooks_->before_trial(g.genes, g.gait, label.direction);
                        if (sup && hooks_->counts().walks_moved > walked) sup->robot_walked();
                        if (sup && sup->stopping()) return stopped();  // stopped during a rescue
                        p.interventions = hooks_->counts().interventions;
                    }
                    p.frames_dropped = frames_dropped;
                    p.frames_late = frames_late;
                    progress_.trial_started(p);

                    TrialRecord rec = runner.run(g.genes, label);
                    frames_dropped += rec.frames_dropped;
                    frames_late += rec.frames_late;
                    if (sup) sup->after_trial(rec);
                    const int64_t trial_id = journal_.commit_trial(rec);
                    if (sup) sup->trial_committed(rec, trial_id);
                    if (hooks_) hooks_->after_trial(rec, trial_id);
                    ++summary.attempts_this_run;
                    ++total_attempts;
                    attempts[{g.gait, rep}] += 1;
                    JournalTrial jt;
                    jt.label = label;
                    jt.valid = rec.valid;
                    jt.score = rec.score;
                    jt.reason = rec.reason;
                    trials.push_back(jt);
                    if (rec.valid) scored_repeats.insert({g.gait, rep});

                    p.trials_done = static_cast<int>(scored_repeats.size());
                    refresh_best(p);
                    if (hooks_) p.interventions = hooks_->counts().interventions;
                    p.frames_dropped = frames_dropped;
                    p.frames_late = frames_late;
                    progress_.trial_finished(p, rec.valid, rec.score, rec.reason);
                    if (rec.valid) break;
                }
            }
        }
    }
    summary.complete = true;
    summary.gaits = static_cast<int>(gaits.size());
    summary.valid_trials = static_cast<int>(scored_repeats.size());
    Progress p;
    refresh_best(p);
    summary.best_gait = p.best_gait;
    summary.best_score = p.best_score;
    finish(summary);
    return summary;
}

}  // namespace gl::trainer
