// spec §5: S = v^kv * d^kd / (W^kw * Lpath), measured on a tracked trial.
#pragma once
#include <string>
#include "config/session_config.h"
#include "trainer/track.h"

namespace gl::trainer {

struct TrackMetrics {
    bool valid = false;
    std::string reason;       // why the track cannot be scored (tracking lost, too short)
    double d_mm = 0;          // straight line, smoothed start to smoothed end
    double v_mm_s = 0;        // d / duration
    double lpath_mm = 0;      // de-noised path length (path_length.h), >= d
    double raw_lpath_mm = 0;  // frame-to-frame sum of the valid samples, for diagnostics
    double duration_s = 0;    // first to last valid sample
    int samples = 0;          // all samples
    int invalid_samples = 0;  // tracker-lost samples (skipped)
};

// Skips invalid samples; the track is invalid when more than max_invalid_fraction of the
// samples are lost, when a run of lost samples spans more than max_gap_s, or when fewer than
// min_samples valid samples remain.
TrackMetrics measure_track(const Track& track, const config::FitnessConfig& cfg);

// S for a valid track and the trial's energy W (mJ). S = 0 when d < min_distance_mm (a
// standing robot has no meaningful straightness). Throws std::invalid_argument when the track
// is invalid or W is not a positive finite number (a missing energy sensor is a failed
// measurement, not a gait that costs nothing).
double fitness_score(const TrackMetrics& m, double w_mj, const config::FitnessConfig& cfg);

}  // namespace gl::trainer
