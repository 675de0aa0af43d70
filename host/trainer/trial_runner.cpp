#include "trainer/trial_runner.h"
#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include "trainer/plain_number.h"
#include "trainer/wall_time.h"

namespace gl::trainer {

void LatencyEstimate::add(double latency_s) {
    kept_.push_back(latency_s);
    if (kept_.size() > kKept) kept_.erase(kept_.begin());
}

double LatencyEstimate::value_s() const {
    if (kept_.empty()) return 0;
    std::vector<double> v = kept_;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double TrialRunner::collect_track(const Genes& genes, TrialRecord& rec, double t_start,
                                  const vision::PoseSample& stand) {
    const double trial_s = trial_.cycles * genes.T_ms() / 1000.0;
    const bool clocked = std::isfinite(t_start);
    vision::PoseSample s;
    // Valid samples of the last non-motion window, oldest first.
    std::deque<vision::PoseSample> window;
    double t0 = NAN;                    // the window's start in the stream's time base
    std::optional<GuardLimits> limits;  // the boundary guard's, from the first valid sample
    // One sample of the window; false once the track is complete.
    auto take = [&](const vision::PoseSample& p) {
        if (p.t_s - t0 > trial_s) return false;  // 7T elapsed: this sample belongs after the trial
        if (p.t_s < t0) return true;             // a frame of the robot before its start
        rec.track.push_back(p);
        if (!p.valid) return true;
        if (!limits) limits = boundary_.limits(p.x_mm, p.y_mm);
        if (boundary_.tripped(p.x_mm, p.y_mm, *limits)) {
            rec.boundary = true;
            robot_.stop();
            return false;
        }
        window.push_back(p);
        // Keep exactly one sample at or before t - window so the test spans the full window.
        while (window.size() > 1 && p.t_s - window[1].t_s >= trial_.non_motion_window_s) window.pop_front();
        if (p.t_s - window.front().t_s >= trial_.non_motion_window_s) {
            double moved = std::hypot(p.x_mm - window.front().x_mm, p.y_mm - window.front().y_mm);
            if (moved < trial_.non_motion_threshold_mm) {
                rec.non_motion = true;
                robot_.stop();
                return false;
            }
        }
        return true;
    };
    // Clocked: the samples wait here until the motion onset (or kMaxLatencyS) fixes the window.
    std::vector<vision::PoseSample> early;
    while (true) {
        if (!poses_.next(s, trial_.pose_timeout_s))
            throw TrialFailure("tracking lost: no pose sample for " + plain_number(trial_.pose_timeout_s, 3) + " s");
        if (!clocked && std::isnan(t0)) t0 = s.t_s;
        if (!std::isnan(t0)) {
            if (!take(s)) return t0;
            continue;
        }
        const double since_start = s.t_s - t_start;
        early.push_back(s);
        const bool moved = stand.valid && s.valid && std::hypot(s.x_mm - stand.x_mm, s.y_mm - stand.y_mm) > kOnsetMm;
        if (!moved && since_start <= kMaxLatencyS) continue;
        if (moved && since_start >= 0 && since_start <= kMaxLatencyS) {
            // The window starts at the last frame in which the LED still stood (the standing
            // place itself when the first frame after the start has moved already).
            vision::PoseSample still = stand;
            for (auto e = early.rbegin() + 1; e != early.rend(); ++e)
                if (e->valid && e->t_s >= t_start) {
                    still = *e;
                    break;
                }
            rec.latency_s = std::max(0.0, still.t_s - t_start);
            latency_.add(rec.latency_s);
            t0 = t_start + rec.latency_s;
            if (still.t_s < t_start) {
                still.t_s = t0;
                rec.track.push_back(still);
            }
        } else {
            t0 = t_start + latency_.value_s();  // no onset seen (a gait that stands still)
        }
        for (const auto& e : early)
            if (!take(e)) return t0;
    }
}

vision::PoseSample TrialRunner::standing_place() {
    vision::PoseSample place;
    const double until = poses_.now_s() + kStandingS;
    int n = 0, frames = 0;
    vision::PoseSample s;
    while (n < kStandingSamples) {
        const double left = until - poses_.now_s();
        if (!(left > 0) || !poses_.next(s, left)) break;
        if (s.reason != vision::SampleReason::camera_gap) ++frames;
        if (!s.valid) continue;
        place.x_mm += (s.x_mm - place.x_mm) / ++n;
        place.y_mm += (s.y_mm - place.y_mm) / n;
        place.t_s = s.t_s;
    }
    if (frames < kStandingSamples)
        throw TrialFailure("camera gap: " + std::to_string(frames) + " frames in the " + plain_number(kStandingS, 3) +
                           " s before START_TRIAL");
    place.valid = n == kStandingSamples;
    place.reason = place.valid ? vision::SampleReason::ok : vision::SampleReason::not_found;
    return place;
}

TrialRecord TrialRunner::run(const Genes& genes, const TrialLabel& label) {
    TrialRecord rec;
    rec.label = label;
    rec.wall_time = utc_timestamp();
    vision::FrameCounts frames_before = poses_.frame_counts();
    try {
        robot_.label(label);
        robot_.hold_start_pose(trial_.settle_s);
        robot_.set_gait(genes);
        poses_.flush();
        frames_before = poses_.frame_counts();  // the frames of the trial itself, from its start pose on
        const bool clocked = std::isfinite(poses_.now_s());
        const vision::PoseSample stand = clocked ? standing_place() : vision::PoseSample{};
        robot_.start_trial(trial_.cycles, label.direction);
        const double t0 = collect_track(genes, rec, clocked ? poses_.now_s() : NAN, stand);
        // The trial's first moments must be seen: a track whose first valid sample comes later
        // than the longest gap allowed after the window's start misses where the robot started.
        if (clocked) {
            double first = NAN;
            int gaps = 0, before = 0;
            for (const auto& p : rec.track) {
                if (p.valid) {
                    first = p.t_s;
                    break;
                }
                ++before;
                gaps += p.reason == vision::SampleReason::camera_gap;
            }
            if (!(first - t0 <= fitness_.max_gap_s))
                throw TrialFailure(std::string(2 * gaps > before ? "camera gap" : "tracking lost") +
                                   ": the trial's first " + plain_number(std::isnan(first) ? 0.0 : first - t0, 3) +
                                   " s unseen");
        }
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
    const vision::FrameCounts frames_after = poses_.frame_counts();
    rec.frames_dropped = frames_after.dropped - frames_before.dropped;
    rec.frames_late = frames_after.late - frames_before.late;
    return rec;
}

}  // namespace gl::trainer
