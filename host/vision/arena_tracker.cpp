#include "vision/arena_tracker.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gl::vision {

cv::Mat arena_mask(const ArenaCalibration& cal, const ArenaSpec& a, cv::Size size, double margin) {
    // The arena rectangle at LED height, traced along its edges so the lens distortion bends
    // the outline as it bends the image.
    const double x0 = -margin, y0 = -margin, x1 = a.length_mm + margin, y1 = a.width_mm + margin;
    std::vector<cv::Point> poly;
    const int n = 24;
    auto edge = [&](double ax, double ay, double bx, double by) {
        for (int i = 0; i < n; ++i) {
            double f = double(i) / n;
            cv::Point2d p = cal.project({ax + f * (bx - ax), ay + f * (by - ay), a.led_height_mm});
            poly.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
        }
    };
    edge(x0, y0, x1, y0);
    edge(x1, y0, x1, y1);
    edge(x1, y1, x0, y1);
    edge(x0, y1, x0, y0);
    cv::Mat m = cv::Mat::zeros(size, CV_8U);
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
    return m;
}

ArenaTracker::ArenaTracker(const ArenaSpec& arena, const ArenaTrackerConfig& cfg)
    : arena_(arena), cfg_(cfg), led_(cfg.led) {}

const ArenaCalibration& ArenaTracker::calibration() const {
    if (!cal_) throw std::logic_error("ArenaTracker: not calibrated yet");
    return *cal_;
}

void ArenaTracker::set_calibration(const ArenaCalibration& cal) {
    cal_ = cal;
    led_.set_search_mask(arena_mask(cal, arena_, cal.intrinsics.image_size, cfg_.search_margin_mm));
}

void ArenaTracker::accumulate_tags(const cv::Mat& grey) {
    if (!detector_) detector_.emplace(cfg_.tags);
    auto found = detector_->detect(grey);
    int known = 0;
    for (const auto& d : found) {
        if (!arena_.find_tag(d.id)) continue;
        ++known;
        auto& [sum, n] = corner_sums_[d.id];
        if (n == 0) sum = {};
        for (size_t k = 0; k < 4; ++k) sum[k] += d.corners[k];
        ++n;
    }
    last_tags_ = found;
    if (known >= cfg_.min_tags) ++frames_with_tags_;
}

PoseSample ArenaTracker::process(const cv::Mat& frame, double t_s) {
    cv::Mat grey;
    if (frame.type() == CV_8UC1) grey = frame;
    else if (frame.type() == CV_8UC3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    else throw std::invalid_argument("ArenaTracker::process: expected an 8-bit grey or BGR frame");
    ++frames_seen_;
    if (!cal_) {
        accumulate_tags(grey);
        if (frames_with_tags_ >= cfg_.calibration_frames ||
            (frames_seen_ >= cfg_.calibration_timeout_frames && frames_with_tags_ > 0)) {
            // Corners averaged over the calibration frames: less noise than any single frame.
            std::vector<TagDetection> avg;
            for (auto& [id, sn] : corner_sums_) {
                TagDetection d;
                d.id = id;
                for (size_t k = 0; k < 4; ++k) d.corners[k] = sn.first[k] / double(sn.second);
                avg.push_back(d);
            }
            Intrinsics intr;
            if (cfg_.intrinsics) {
                intr = cfg_.intrinsics->scaled_to(grey.size());
            } else {
                intr = estimate_intrinsics_from_tags(avg, arena_, grey.size());
            }
            cal_ = calibrate_arena(avg, arena_, intr, cfg_.min_tags);
            detector_.reset();
            led_.set_search_mask(arena_mask(*cal_, arena_, grey.size(), cfg_.search_margin_mm));
            led_.reset();
        } else if (frames_seen_ >= cfg_.calibration_timeout_frames) {
            std::string ids;
            for (const auto& d : last_tags_) ids += (ids.empty() ? "" : ", ") + std::to_string(d.id);
            throw std::runtime_error("arena calibration: fewer than " + std::to_string(cfg_.min_tags) +
                                     " arena tags found in the first " + std::to_string(frames_seen_) +
                                     " frames (detected ids: " + (ids.empty() ? "none" : ids) + ")");
        }
    }
    PoseSample s;
    s.t_s = t_s;
    // No LED search before the arena is known: without the arena mask a bright tag cell could
    // be taken for the LED.
    if (!cal_) return s;
    last_obs_ = led_.update(grey, t_s);
    if (last_obs_.valid) {
        cv::Point2d p = cal_->floor_projection(last_obs_.px, arena_.led_height_mm);
        s.x_mm = p.x;
        s.y_mm = p.y;
        s.valid = std::isfinite(p.x) && std::isfinite(p.y);
    }
    return s;
}

}  // namespace gl::vision
