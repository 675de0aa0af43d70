#include "trainer/trial_runner.h"
#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include "trainer/plain_number.h"
#include "trainer/wall_time.h"

namespace gl::trainer {

void TrialRunner::collect_track(const Genes& genes, TrialRecord& rec) {
    const double trial_s = trial_.cycles * genes.T_ms() / 1000.0;
    vision::PoseSample s;
    // Valid samples of the last non-motion window, oldest first.
    std::deque<vision::PoseSample> window;
    double t0 = NAN;
    std::optional<GuardLimits> limits;  // the boundary guard's, from the first valid sample
    while (true) {
        if (!poses_.next(s, trial_.pose_timeout_s))
            throw TrialFailure("tracking lost: no pose sample for " + plain_number(trial_.pose_timeout_s, 3) + " s");
        if (std::isnan(t0)) t0 = s.t_s;
        if (s.t_s - t0 > trial_s) break;  // 7T elapsed: this sample belongs after the trial
        rec.track.push_back(s);
        if (!s.valid) continue;
        if (!limits) limits = boundary_.limits(s.x_mm, s.y_mm);
        if (boundary_.tripped(s.x_mm, s.y_mm, *limits)) {
            rec.boundary = true;
            robot_.stop();
            break;
        }
        window.push_back(s);
        // Keep exactly one sample at or before t - window so the test spans the full window.
        while (window.size() > 1 && s.t_s - window[1].t_s >= trial_.non_motion_window_s) window.pop_front();
        if (s.t_s - window.front().t_s >= trial_.non_motion_window_s) {
            double moved = std::hypot(s.x_mm - window.front().x_mm, s.y_mm - window.front().y_mm);
            if (moved < trial_.non_motion_threshold_mm) {
                rec.non_motion = true;
                robot_.stop();
                break;
            }
        }
    }
}

TrialRecord TrialRunner::run(const Genes& genes, const TrialLabel& label) {
    TrialRecord rec;
    rec.label = label;
    rec.wall_time = utc_timestamp();
    try {
        robot_.label(label);
        robot_.hold_start_pose(trial_.settle_s);
        robot_.set_gait(genes);
        poses_.flush();
        robot_.start_trial(trial_.cycles, label.direction);
        collect_track(genes, rec);
        const bool early = rec.non_motion || rec.boundary;
        const double remaining = early ? 0.0 : trial_.cycles * genes.T_ms() / 1000.0;
        TrialOutcome out = robot_.wait_trial_done(remaining + trial_.done_timeout_s);
        rec.w_mj = out.energy_mj;
        rec.charge_mas = out.charge_mas;
        rec.robot_duration_s = out.duration_s;
        rec.end_reason = rec.non_motion ? "non_motion" : rec.boundary ? "boundary" : out.end_reason;
        rec.telemetry = out.telemetry;
        if (!out.failure.empty()) throw TrialFailure(out.failure);
        if (!std::isfinite(out.energy_mj) || out.energy_mj <= 0)
            throw TrialFailure("energy sensor: W = " + plain_number(out.energy_mj) + " mJ");
        rec.metrics = measure_track(rec.track, fitness_);
        if (!rec.metrics.valid) throw TrialFailure(rec.metrics.reason);
        rec.score = fitness_score(rec.metrics, rec.w_mj, fitness_);
        if (rec.boundary) {
            // S ~ v^2 / (P t) for a steady gait: the partial track's score is scaled by the
            // fraction of the trial it lasted, so stopping early is neither a gain nor a loss.
            const double full_s = trial_.cycles * genes.T_ms() / 1000.0;
            rec.score *= std::min(1.0, rec.metrics.duration_s / full_s);
        }
        rec.valid = true;
    } catch (const TrialFailure& e) {
        robot_.stop();
        rec.valid = false;
        rec.reason = e.what();
        rec.score = 0;
    }
    return rec;
}

}  // namespace gl::trainer
