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

cv::Mat tag_mask(const ArenaCalibration& cal, const ArenaSpec& a, const std::vector<TagDetection>& detected,
                 cv::Size size, int margin_px) {
    cv::Mat m = cv::Mat::zeros(size, CV_8U);
    std::vector<std::vector<cv::Point>> polys;
    for (const auto& t : a.tags) {
        const double h = 0.5 * t.size_mm * 10.0 / 8.0;  // the white border adds a cell each side
        std::vector<cv::Point> poly;
        const double corners[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
        for (const auto& c : corners) {
            cv::Point2d p = cal.project({t.x_mm + c[0], t.y_mm + c[1], 0});
            poly.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
        }
        polys.push_back(poly);
    }
    for (const auto& d : detected) {
        // The detection is the black square; its white border is a quarter of it each side.
        std::vector<cv::Point> poly;
        for (const auto& c : d.corners) {
            cv::Point2d p = d.centre + (c - d.centre) * 1.25;
            poly.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
        }
        polys.push_back(poly);
    }
    // One at a time: fillPoly's even-odd rule would hollow out a spec square and its detection.
    for (const auto& p : polys) cv::fillConvexPoly(m, p, cv::Scalar(255));
    if (margin_px > 0)
        cv::dilate(m, m, cv::getStructuringElement(cv::MORPH_RECT, {2 * margin_px + 1, 2 * margin_px + 1}));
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
    start_led_search(cal.intrinsics.image_size);
}

void ArenaTracker::start_led_search(cv::Size size) {
    led_.set_search_mask(arena_mask(*cal_, arena_, size, cfg_.search_margin_mm));
    led_.set_static_mask(tag_mask(*cal_, arena_, last_tags_, size, cfg_.tag_margin_px));
    if (expected_mm_) {
        const cv::Point2d c = cal_->project({expected_mm_->x, expected_mm_->y, arena_.led_height_mm});
        const cv::Point2d e =
            cal_->project({expected_mm_->x + cfg_.start_radius_mm, expected_mm_->y, arena_.led_height_mm});
        led_.expect_at(c, cv::norm(e - c));
    }
}

void ArenaTracker::expect_led_at(double x_mm, double y_mm) {
    expected_mm_ = cv::Point2d(x_mm, y_mm);
    if (cal_) start_led_search(cal_->intrinsics.image_size);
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
            start_led_search(grey.size());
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
    s.reason = last_obs_.reason;
    if (last_obs_.valid) {
        cv::Point2d p = cal_->floor_projection(last_obs_.px, arena_.led_height_mm);
        s.x_mm = p.x;
        s.y_mm = p.y;
        s.valid = std::isfinite(p.x) && std::isfinite(p.y);
        s.confidence = float(last_obs_.confidence);
        if (!s.valid) s.reason = SampleReason::not_found;
    }
    return s;
}

}  // namespace gl::vision
