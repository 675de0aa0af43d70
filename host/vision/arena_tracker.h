// The tracking pipeline for one camera, without threads: calibrates the arena from the tags
// visible in the first frames, then turns each frame into the LED's floor position in the arena
// frame (parallax-corrected). The physics twin calls VirtualCamera::render() + process() per
// frame in virtual time; CapturePoseStream runs it behind a capture thread.
#pragma once
#include <map>
#include <optional>
#include <opencv2/core.hpp>

#include "vision/arena_calibration.h"
#include "vision/arena_spec.h"
#include "vision/led_tracker.h"
#include "vision/pose_stream.h"
#include "vision/tag_detector.h"

namespace gl::vision {

struct ArenaTrackerConfig {
    std::optional<Intrinsics> intrinsics;  // none: estimated from the tags (see arena_calibration.h)
    int calibration_frames = 5;            // frames whose tag corners are averaged
    int calibration_timeout_frames = 60;   // give up (throw) if the tags are not seen by then
    int min_tags = 2;
    double search_margin_mm = 20;  // the LED is looked for over the arena plus this margin
    int tag_margin_px = 4;         // the tags' static mask grown by this
    double start_radius_mm = 60;   // expect_led_at(): how far from it the first lock may be
    LedTrackerConfig led;
    TagDetectorConfig tags;
};

// Non-zero where the LED can be imaged: the arena (plus margin) at LED height.
cv::Mat arena_mask(const ArenaCalibration& cal, const ArenaSpec& arena, cv::Size size, double margin_mm);
// Non-zero on the tags: each arena tag's printed square (white border included) on the floor,
// and each detected quadrilateral, grown by margin_px.
cv::Mat tag_mask(const ArenaCalibration& cal, const ArenaSpec& arena, const std::vector<TagDetection>& detected,
                 cv::Size size, int margin_px);

class ArenaTracker {
public:
    ArenaTracker(const ArenaSpec& arena, const ArenaTrackerConfig& cfg = {});
    // Until calibrated the samples are invalid. Throws std::runtime_error if the tags are still
    // not found after calibration_timeout_frames frames.
    PoseSample process(const cv::Mat& frame, double t_s);
    bool calibrated() const { return cal_.has_value(); }
    const ArenaCalibration& calibration() const;
    // Use a calibration made elsewhere (e.g. loaded from a file) and skip the tag stage.
    void set_calibration(const ArenaCalibration& cal);
    const LedObservation& last_observation() const { return last_obs_; }
    const LedTracker& led_tracker() const { return led_; }
    const ArenaSpec& arena() const { return arena_; }
    // Where the LED stands when tracking starts (the robot's start pose, arena mm): the first
    // lock takes the spot there, not a brighter static one elsewhere.
    void expect_led_at(double x_mm, double y_mm);

private:
    void accumulate_tags(const cv::Mat& grey);
    void start_led_search(cv::Size size);

    ArenaSpec arena_;
    ArenaTrackerConfig cfg_;
    LedTracker led_;
    std::optional<TagDetector> detector_;
    std::optional<ArenaCalibration> cal_;
    std::map<int, std::pair<std::array<cv::Point2d, 4>, int>> corner_sums_;
    std::vector<TagDetection> last_tags_;
    int frames_seen_ = 0, frames_with_tags_ = 0;
    LedObservation last_obs_;
    std::optional<cv::Point2d> expected_mm_;
};

}  // namespace gl::vision
