#include "vision/led_tracker.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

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

LedTracker::LedTracker(const LedTrackerConfig& cfg) : cfg_(cfg) {}

void LedTracker::reset() {
    state_ = TrackState::Searching;
    have_velocity_ = false;
    missed_ = 0;
}

bool LedTracker::passes_gates(const BlobMeasurement& m) const {
    return m.ok && m.contrast >= cfg_.min_contrast && m.area_half_max >= cfg_.min_area &&
           m.area_half_max <= cfg_.max_area && m.edge_fraction <= cfg_.max_edge_fraction;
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
    cv::circle(update_mask_, cv::Point(int(last_px_.x), int(last_px_.y)), cfg_.background_exclusion_px, cv::Scalar(0),
               -1);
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
    cv::Rect roi(0, 0, grey.cols, grey.rows);
    if (locked) {
        int r = int(std::ceil(reach)) + cfg_.measure_half_window;
        roi = cv::Rect(int(pred.x) - r, int(pred.y) - r, 2 * r + 1, 2 * r + 1) & roi;
    }
    // Dense scan in a small ROI; in a full-frame search every other pixel (the spot is > 2 px wide).
    const int step = locked ? 1 : 2;
    auto cands = find_spot_candidates(grey, roi, locked ? cfg_.min_contrast * 0.6 : cfg_.min_contrast * 0.4,
                                      cfg_.measure_half_window, step, cfg_.max_candidates);
    bool found = false;
    BlobMeasurement best;
    double best_score = 0;
    for (const auto& c : cands) {
        if (!mask_.empty() && (mask_.size() != grey.size() || !mask_.at<uint8_t>(c))) continue;
        BlobMeasurement m = measure_blob(grey, cv::Point2d(c.x, c.y), cfg_.measure_half_window, 3, &bg_, &bg_valid_);
        if (!passes_gates(m)) {
            ++obs.rejected;
            continue;
        }
        double score;
        if (state_ == TrackState::Searching) {
            score = m.contrast;  // first lock: the brightest compact spot
        } else {
            double d = cv::norm(m.centre - pred);
            if (d > reach) {  // implausible jump: a second bright spot, not the LED
                ++obs.rejected;
                continue;
            }
            score = 1.0 / (1.0 + d);  // nearest to the prediction
        }
        if (!found || score > best_score) {
            found = true;
            best = m;
            best_score = score;
        }
    }
    if (found) {
        if (locked && dt > 0) {
            cv::Point2d v = (best.centre - last_px_) / dt;
            // Smooth the velocity: the prediction only has to keep the ROI on the spot.
            velocity_ = have_velocity_ ? 0.5 * velocity_ + 0.5 * v : v;
            have_velocity_ = true;
        } else {
            velocity_ = {0, 0};
            have_velocity_ = false;
        }
        last_px_ = best.centre;
        last_t_ = t;
        missed_ = 0;
        state_ = TrackState::Tracking;
        obs.valid = true;
        obs.px = best.centre;
        obs.blob = best;
    } else if (state_ != TrackState::Searching) {
        ++missed_;
        state_ = missed_ > cfg_.max_coast_frames ? TrackState::Lost : TrackState::Coasting;
        if (state_ == TrackState::Lost) have_velocity_ = false;
    }
    obs.state = state_;
    update_background(grey);
    return obs;
}

}  // namespace gl::vision
