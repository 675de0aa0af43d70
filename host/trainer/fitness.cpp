#include "trainer/fitness.h"
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include "trainer/path_length.h"
#include "trainer/plain_number.h"

namespace gl::trainer {

namespace {

// Why the track's samples are invalid, most frequent first: " (occluded 12, not_found 3)";
// `camera` is set when most of them are camera gaps (the camera, not the LED, failed).
std::string invalid_reasons(const Track& track, bool& camera) {
    int counts[8] = {};
    for (const auto& s : track)
        if (!s.valid) ++counts[std::min<std::size_t>(static_cast<std::size_t>(s.reason), 7)];
    int invalid = 0;
    for (int c : counts) invalid += c;
    camera = 2 * counts[static_cast<int>(vision::SampleReason::camera_gap)] > invalid;
    std::string out;
    for (int n = 0; n < 7; ++n) {
        int best = -1;
        for (int r = 0; r < 8; ++r)
            if (counts[r] > 0 && (best < 0 || counts[r] > counts[best])) best = r;
        if (best < 0) break;
        out += (out.empty() ? " (" : ", ") + std::string(vision::to_string(static_cast<vision::SampleReason>(best))) +
               " " + std::to_string(counts[best]);
        counts[best] = 0;
    }
    return out.empty() ? out : out + ")";
}

}  // namespace

TrackMetrics measure_track(const Track& track, const config::FitnessConfig& cfg) {
    TrackMetrics m;
    m.samples = static_cast<int>(track.size());
    std::vector<Point2> pts;
    double first_t = 0, last_t = 0, last_valid_t = 0, longest_gap = 0;
    bool in_gap = false, any_valid = false;
    for (const auto& s : track) {
        if (!s.valid) {
            ++m.invalid_samples;
            in_gap = any_valid;  // a gap counts from the last valid sample
            continue;
        }
        if (!any_valid) first_t = s.t_s;
        if (in_gap) longest_gap = std::max(longest_gap, s.t_s - last_valid_t);
        in_gap = false;
        any_valid = true;
        last_valid_t = last_t = s.t_s;
        pts.push_back({s.x_mm, s.y_mm});
    }
    if (in_gap && !track.empty()) longest_gap = std::max(longest_gap, track.back().t_s - last_valid_t);
    if (!any_valid && !track.empty()) longest_gap = track.back().t_s - track.front().t_s;

    bool camera = false;
    const std::string why = invalid_reasons(track, camera);
    // "camera gap" when the frames were missing, "tracking lost" when the LED was not seen.
    const std::string lost = camera ? "camera gap" : "tracking lost";
    if (m.samples > 0 && m.invalid_samples > cfg.max_invalid_fraction * m.samples) {
        m.reason = lost + ": " + std::to_string(m.invalid_samples) + " of " + std::to_string(m.samples) +
                   " samples invalid" + why;
        return m;
    }
    if (longest_gap > cfg.max_gap_s) {
        m.reason = lost + " for " + plain_number(longest_gap, 3) + " s" + why;
        return m;
    }
    if (static_cast<int>(pts.size()) < cfg.min_samples) {
        m.reason =
            "too few valid samples (" + std::to_string(pts.size()) + ", need " + std::to_string(cfg.min_samples) + ")";
        return m;
    }
    m.duration_s = last_t - first_t;
    if (!(m.duration_s > 0)) {
        m.reason = "track spans no time";
        return m;
    }
    auto smoothed = smooth_path(pts, {cfg.median_window, cfg.smooth_window, cfg.path_step_mm});
    m.d_mm = std::hypot(smoothed.back().x - smoothed.front().x, smoothed.back().y - smoothed.front().y);
    m.v_mm_s = m.d_mm / m.duration_s;
    m.lpath_mm = resampled_length(smoothed, cfg.path_step_mm);
    m.raw_lpath_mm = raw_length(pts);
    m.valid = true;
    return m;
}

double fitness_score(const TrackMetrics& m, double w_mj, const config::FitnessConfig& cfg) {
    if (!m.valid) throw std::invalid_argument("cannot score an invalid track: " + m.reason);
    if (!std::isfinite(w_mj) || w_mj <= 0)
        throw std::invalid_argument("energy W = " + plain_number(w_mj) + " mJ: must be a positive number");
    if (m.d_mm < cfg.min_distance_mm || m.lpath_mm <= 0) return 0.0;
    return std::pow(m.v_mm_s, cfg.kv) * std::pow(m.d_mm, cfg.kd) / (std::pow(w_mj, cfg.kw) * m.lpath_mm);
}

}  // namespace gl::trainer
