#include "vision/led_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace gl::vision {

const char* to_string(TrackState s) {
    switch (s) {
    case TrackState::Searching: return "searching";
    case TrackState::Tracking: return "tracking";
    case TrackState::Coasting: return "coasting";
    case TrackState::Lost: return "lost";
    }
    return "?";
}

namespace {

// Radius of the spot's extent (pixels above a tenth of its peak) as if it were a disc.
double extent_radius(double area_tenth) { return std::sqrt(std::max(1.0, area_tenth) / CV_PI); }

}  // namespace

LedTracker::LedTracker(const LedTrackerConfig& cfg) : cfg_(cfg) {}

void LedTracker::reset() {
    state_ = TrackState::Searching;
    have_velocity_ = false;
    missed_ = 0;
}

double LedTracker::model_match(const BlobMeasurement& m, bool& too_big) const {
    too_big = false;
    if (!m.ok || m.contrast < cfg_.min_contrast || m.area_half_max < cfg_.min_area ||
        m.edge_fraction > cfg_.max_edge_fraction)
        return 0;
    if (!model_.seeded) return 0.5;
    const double rf = m.flux / model_.flux, rc = m.contrast / model_.contrast;
    const double ra = (m.area_half_max + 1.0) / (model_.area + 1.0);
    const double re = (m.area_tenth + 1.0) / (model_.extent + 1.0);
    const double tf = cfg_.flux_tolerance, tc = cfg_.contrast_tolerance, ta = cfg_.area_tolerance,
                 te = cfg_.extent_tolerance;
    if (rf > tf || ra > ta || re > te) {
        too_big = true;
        return 0;
    }
    if (rf < 1 / tf || rc < 1 / tc || rc > tc || ra < 1 / ta || re < 1 / te) return 0;
    // Each ratio scored in log space, the tolerance at two standard deviations.
    auto g = [](double r, double tol) {
        const double z = 2 * std::log(r) / std::log(tol);
        return std::exp(-0.5 * z * z);
    };
    return g(rf, tf) * g(rc, tc) * g(ra, ta) * g(re, te);
}

void LedTracker::learn(const BlobMeasurement& m, bool still) {
    auto set_window = [&] {
        model_.half_window = std::clamp(int(std::ceil(1.2 * extent_radius(model_.extent) + 1)),
                                        std::min(4, cfg_.max_half_window), cfg_.max_half_window);
    };
    if (!model_.seeded) {
        model_ = LedModel{
            true, 0, m.contrast, m.flux, double(m.area_half_max), double(m.area_tenth), double(m.saturated), 5};
        set_window();
        return;
    }
    double w;
    if (still && model_.still_frames < cfg_.learn_frames) w = 1.0 / (++model_.still_frames + 1);
    else w = cfg_.adapt_alpha;
    auto mix = [w](double& a, double b) { a += w * (b - a); };
    mix(model_.contrast, m.contrast);
    mix(model_.flux, m.flux);
    // Size only from a standing or slow spot: a blurred streak is not the LED's shape.
    if (still || !have_velocity_ || cv::norm(velocity_) < 100) {
        mix(model_.area, m.area_half_max);
        mix(model_.extent, m.area_tenth);
        mix(model_.saturated, m.saturated);
        set_window();
    }
}

void LedTracker::update_background(const cv::Mat& grey) {
    // Only while locked: then the LED's own position is known and left out of the model.
    if (state_ != TrackState::Tracking) return;
    if (bg_.size() != grey.size()) {
        bg_ = cv::Mat::zeros(grey.size(), CV_32F);
        bg_valid_ = cv::Mat::zeros(grey.size(), CV_8U);
        frame_no_ = 0;
    }
    if (frame_no_++ % std::max(1, cfg_.background_interval) != 0) return;
    update_mask_.create(grey.size(), CV_8U);
    update_mask_.setTo(255);
    const int excl = int(std::ceil(2 * extent_radius(model_.extent))) + 8;
    cv::circle(update_mask_, cv::Point(int(last_px_.x), int(last_px_.y)), excl, cv::Scalar(0), -1);
    // Pixels seen for the first time are copied; known ones are averaged in (less noise).
    cv::Mat fresh;
    cv::bitwise_and(update_mask_, ~bg_valid_, fresh);
    cv::Mat gf;
    grey.convertTo(gf, CV_32F);
    gf.copyTo(bg_, fresh);
    cv::Mat known;
    cv::bitwise_and(update_mask_, bg_valid_, known);
    cv::accumulateWeighted(gf, bg_, cfg_.background_alpha, known);
    bg_valid_ |= update_mask_;
    // The 8-bit background the candidate search subtracts: 0 where unknown (the raw frame).
    bg_.convertTo(bg8_, CV_8U);
    bg8_.setTo(0, ~bg_valid_);
}

const cv::Mat& LedTracker::difference(const cv::Mat& grey, cv::Rect roi) {
    if (bg8_.size() != grey.size()) return grey;
    diff_.create(grey.size(), CV_8U);
    cv::subtract(grey(roi), bg8_(roi), diff_(roi));
    return diff_;
}

cv::Point2d LedTracker::predict(double t) const {
    if (!have_velocity_) return last_px_;
    // Constant velocity over short gaps only; beyond that the last position is the best guess.
    double dt = std::min(t - last_t_, 0.2);
    return last_px_ + velocity_ * dt;
}

LedObservation LedTracker::update(const cv::Mat& grey, double t) {
    if (grey.type() != CV_8UC1) throw std::invalid_argument("LedTracker::update: expected a CV_8UC1 frame");
    LedObservation obs;
    obs.t_s = t;
    const bool locked = state_ == TrackState::Tracking || state_ == TrackState::Coasting;
    const double dt = std::max(0.0, t - last_t_);
    const cv::Point2d pred = predict(t);
    // How far the LED may be from the prediction.
    const double reach = cfg_.roi_margin_px + cfg_.max_speed_px_s * dt;
    const cv::Rect frame(0, 0, grey.cols, grey.rows);
    const int hw0 = model_.seeded ? model_.half_window : cfg_.measure_half_window;
    cv::Rect roi = frame;
    if (locked) {
        int r = int(std::ceil(reach)) + hw0;
        roi = cv::Rect(int(pred.x) - r, int(pred.y) - r, 2 * r + 1, 2 * r + 1) & frame;
    }
    // The rings the candidate test compares against: beyond the spot's clipped core. Before the
    // LED is known, two scales (a small spot, and one with a broad saturated core).
    std::vector<int> rings;
    if (model_.seeded) rings.push_back(std::clamp(int(std::lround(1.2 * extent_radius(model_.extent))) + 2, 3, 24));
    else rings = {5, 14};
    const int max_ring = *std::max_element(rings.begin(), rings.end());
    const cv::Rect droi =
        cv::Rect(roi.x - max_ring, roi.y - max_ring, roi.width + 2 * max_ring, roi.height + 2 * max_ring) & frame;
    const cv::Mat& img = difference(grey, droi);
    // Candidates only in the search mask and, while searching the whole frame, off the static
    // features the background does not know yet (tag cells would crowd out a dim LED).
    const cv::Mat* allowed = mask_.size() == grey.size() ? &mask_ : nullptr;
    if (!locked && static_mask_.size() == grey.size()) {
        allowed_ = mask_.size() == grey.size() ? mask_.clone() : cv::Mat(grey.size(), CV_8U, cv::Scalar(255));
        if (bg_valid_.size() == grey.size()) allowed_.setTo(0, static_mask_ & ~bg_valid_);
        else allowed_.setTo(0, static_mask_);
        allowed = &allowed_;
    }
    // Dense scan in a small ROI; in a full-frame search every other pixel (the spot is > 2 px wide).
    const int step = locked ? 1 : 2;
    std::vector<cv::Point> seeds;
    for (int ring : rings) {
        auto c = find_spot_candidates(img, roi, cfg_.min_contrast * 0.6, ring, step, cfg_.max_candidates, allowed);
        for (const auto& p : c) {
            bool dup = false;
            for (const auto& q : seeds) dup = dup || (std::abs(p.x - q.x) <= 3 && std::abs(p.y - q.y) <= 3);
            if (!dup) seeds.push_back(p);
        }
    }
    const bool have_bg = bg_valid_.size() == grey.size();
    std::vector<Candidate> fits;
    int rejected_static = 0, merged = 0;
    for (const auto& c : seeds) {
        // A known LED does not grow past twice its window (a streak included): a spot that
        // would need more is something else, and a window that large only adds noise.
        const int max_hw =
            model_.seeded ? std::min(cfg_.max_half_window, 2 * model_.half_window + 2) : cfg_.max_half_window;
        BlobMeasurement m =
            measure_blob_adaptive(grey, cv::Point2d(c.x, c.y), hw0, max_hw, cfg_.max_edge_fraction, &bg_, &bg_valid_);
        if (!m.ok) continue;
        // Two seeds on one spot (a flat saturated core) converge to one centroid.
        bool same = false;
        for (const auto& f : fits) same = same || cv::norm(f.m.centre - m.centre) < 0.5 + extent_radius(m.area_tenth);
        if (same) continue;
        const cv::Point mc(int(std::lround(m.centre.x)), int(std::lround(m.centre.y)));
        if (!frame.contains(mc)) continue;
        // On a static feature: rejected unless the background knows the place and the LED is
        // locked and expected there (passing over a tag).
        const bool on_static = static_mask_.size() == grey.size() && static_mask_.at<uint8_t>(mc);
        const bool bg_known = have_bg && bg_valid_.at<uint8_t>(mc);
        if (on_static && !(bg_known && locked)) {
            ++rejected_static;
            ++obs.rejected;
            continue;
        }
        bool too_big = false;
        const double conf = model_match(m, too_big);
        const double d = cv::norm(m.centre - pred);
        if (conf <= 0) {
            if (too_big && state_ != TrackState::Searching && d <= reach) ++merged;
            ++obs.rejected;
            continue;
        }
        if (state_ != TrackState::Searching && d > reach) {  // implausible jump: not the LED
            ++obs.rejected;
            continue;
        }
        fits.push_back({m, d, conf});
    }
    bool found = false, ambiguous = false;
    Candidate best;
    if (!fits.empty()) {
        if (state_ == TrackState::Searching) {
            if (expect_) {
                // The known start: the fit nearest it, within its radius.
                for (const auto& f : fits) {
                    const double de = cv::norm(f.m.centre - expect_->first);
                    if (de <= expect_->second && (!found || de < cv::norm(best.m.centre - expect_->first))) {
                        best = f;
                        found = true;
                    }
                }
            } else {
                // The brightest compact spot (with a clipped core: the one with the most light).
                auto score = [](const BlobMeasurement& m) {
                    return m.contrast + (m.saturated > 0 ? 1e-3 * m.flux : 0);
                };
                for (const auto& f : fits)
                    if (!found || score(f.m) > score(best.m)) {
                        best = f;
                        found = true;
                    }
            }
        } else {
            std::sort(fits.begin(), fits.end(), [](const Candidate& a, const Candidate& b) { return a.d < b.d; });
            best = fits[0];
            found = true;
            // A second fit about as near as the best: no way to tell which is the LED.
            if (fits.size() > 1 && fits[1].d < (1 + cfg_.ambiguous_margin) * fits[0].d + 3) ambiguous = true;
            // The LED merged with another spot right at the prediction: its centroid is biased.
            if (merged > 0 && fits[0].d > 0.5 * reach) ambiguous = true;
        }
    }
    if (found && !ambiguous) {
        const bool still = locked && cv::norm(best.m.centre - last_px_) < cfg_.still_px;
        if (locked && dt > 0) {
            cv::Point2d v = (best.m.centre - last_px_) / dt;
            // Smooth the velocity: the prediction only has to keep the ROI on the spot.
            velocity_ = have_velocity_ ? 0.5 * velocity_ + 0.5 * v : v;
            have_velocity_ = true;
        } else {
            velocity_ = {0, 0};
            have_velocity_ = false;
        }
        if (best.confidence >= cfg_.min_adapt_confidence || !model_.seeded) learn(best.m, still);
        last_px_ = best.m.centre;
        last_t_ = t;
        missed_ = 0;
        state_ = TrackState::Tracking;
        obs.valid = true;
        obs.reason = SampleReason::ok;
        obs.px = best.m.centre;
        obs.blob = best.m;
        obs.confidence = best.confidence;
    } else {
        const bool was_locked = locked;
        if (state_ != TrackState::Searching) {
            ++missed_;
            state_ = missed_ > cfg_.max_coast_frames ? TrackState::Lost : TrackState::Coasting;
            if (state_ == TrackState::Lost) have_velocity_ = false;
        }
        if (ambiguous || merged > 0) obs.reason = SampleReason::ambiguous;
        else if (rejected_static > 0) obs.reason = SampleReason::rejected_static;
        else if (was_locked && state_ == TrackState::Coasting) obs.reason = SampleReason::occluded;
        else obs.reason = SampleReason::not_found;
    }
    obs.state = state_;
    update_background(grey);
    return obs;
}

}  // namespace gl::vision
