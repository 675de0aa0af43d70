// The IR LED tracker: finds the LED in a grey frame at sub-pixel accuracy and follows it with a
// region of interest.
//
// The LED's look is measured, not assumed: the first lock (the brightest compact spot, or the
// one at the expected start position) seeds a model of the spot (peak above the background,
// flux, extent, saturated pixels) that the frames where it stands still refine, and that then
// adapts slowly (exposure drift, a dimming LED). Candidates are gated against that model with
// tolerances, so spots from sigma 1 px to 6 px, dim or with a clipped core, track alike.
//
// Nothing static is the LED: once locked, the tracker keeps a background model of the scene
// without the LED and looks for the LED in the frame minus that background, where tags, lamps
// and static reflections vanish; before the background covers a place, candidates on the
// static mask (the tags' quadrilaterals) are rejected. Candidates outside the search mask (the
// arena at LED height) are never considered.
//
// Plausible motion: a candidate farther from the predicted position than the LED could have
// moved is rejected; two candidates that both fit are ambiguous (no position); a spot near the
// prediction that is far brighter or larger than the model is the LED merged with another
// spot (ambiguous). When the LED is not found for a few frames the tracker declares itself lost
// and searches the whole frame, re-acquiring only where the LED could have moved since.
#pragma once
#include <opencv2/core.hpp>
#include <optional>

#include "vision/blob_measure.h"
#include "vision/pose_stream.h"

namespace gl::vision {

enum class TrackState {
    Searching,  // never locked (or reset): full-frame search, no motion constraint
    Tracking,   // locked, measured in this frame
    Coasting,   // locked but missed in the last frame(s): searching a grown ROI
    Lost,       // missed more than max_coast_frames: full-frame search with a motion bound
};
const char* to_string(TrackState s);

struct LedTrackerConfig {
    int measure_half_window = 5;      // first centroid window (11x11); grown for larger spots
    int max_half_window = 24;         // largest window (a sigma 6 px spot with a clipped core)
    double min_contrast = 20;         // grey levels above the local background, any LED
    int min_area = 2;                 // pixels above half the contrast: rejects hot pixels
    double max_edge_fraction = 0.25;  // a spot that overflows the largest window is no LED
    double max_speed_px_s = 600;      // plausible LED image speed
    double roi_margin_px = 10;
    int max_coast_frames = 5;
    size_t max_candidates = 8;
    // The LED's model: seeded by the first lock, averaged over the first learn_frames frames
    // in which the spot stands still (< still_px between frames), then adapted by adapt_alpha
    // per accepted frame.
    int learn_frames = 12;
    double still_px = 0.5;
    double adapt_alpha = 0.02;
    // Tolerances around the model: measured / model within [1/x, x].
    double flux_tolerance = 1.8;
    double contrast_tolerance = 2.6;
    double area_tolerance = 4.0;        // pixels above half the peak: a blurred streak has more
    double extent_tolerance = 3.0;      // pixels above a tenth of the peak
    double min_adapt_confidence = 0.3;  // a poorer match does not move the model
    double ambiguous_margin = 0.3;      // a second fit closer than (1 + this) x the best: ambiguous
    int background_interval = 8;        // frames between background model updates
    double background_alpha = 0.3;      // weight of the new frame in an update
};

// The LED's spot as learned from the frames.
struct LedModel {
    bool seeded = false;
    int still_frames = 0;  // frames averaged in while standing still
    double contrast = 0, flux = 0, area = 0, extent = 0, saturated = 0;
    int half_window = 5;
};

struct LedObservation {
    bool valid = false;
    cv::Point2d px{0, 0};  // distorted pixel coordinates
    double t_s = 0;
    TrackState state = TrackState::Searching;
    SampleReason reason = SampleReason::not_found;  // ok when valid
    double confidence = 0;                          // 0..1: match to the model
    BlobMeasurement blob;
    int rejected = 0;  // candidates the gates turned down in this frame
};

class LedTracker {
public:
    explicit LedTracker(const LedTrackerConfig& cfg = {});
    // `grey` must be CV_8UC1. Timestamps must not go backwards.
    LedObservation update(const cv::Mat& grey, double t_s);
    TrackState state() const { return state_; }
    void reset();  // forgets the lock (keeps the background model and the LED's model)
    // The scene without the LED (CV_32F) and where it is known (CV_8U, non-zero).
    const cv::Mat& background() const { return bg_; }
    const cv::Mat& background_valid() const { return bg_valid_; }
    // Only spots where `mask` (CV_8UC1, frame size) is non-zero are candidates: the image of the
    // arena at LED height, so tags and lamps outside the arena never look like the LED. Empty: all.
    void set_search_mask(const cv::Mat& mask) { mask_ = mask; }
    // Non-zero on static features (the tags' quadrilaterals): a candidate there is rejected
    // unless the background model knows the place (then the feature is subtracted away).
    void set_static_mask(const cv::Mat& mask) { static_mask_ = mask; }
    // The first lock takes the spot nearest `px` within radius_px (the robot's known start).
    void expect_at(cv::Point2d px, double radius_px) { expect_ = std::make_pair(px, radius_px); }
    const LedModel& model() const { return model_; }
    const LedTrackerConfig& config() const { return cfg_; }

private:
    struct Candidate {
        BlobMeasurement m;
        double d = 0;  // distance to the prediction (px)
        double confidence = 0;
    };
    // 0 when it fails; else a confidence in (0, 1]. `too_big`: it fails by being far brighter or
    // larger than the model (the LED merged with another spot).
    double model_match(const BlobMeasurement& m, bool& too_big) const;
    void learn(const BlobMeasurement& m, bool still);
    cv::Point2d predict(double t_s) const;
    void update_background(const cv::Mat& grey);
    const cv::Mat& difference(const cv::Mat& grey, cv::Rect roi);

    LedTrackerConfig cfg_;
    cv::Mat mask_, static_mask_;
    std::optional<std::pair<cv::Point2d, double>> expect_;
    LedModel model_;
    cv::Mat bg_, bg_valid_, bg8_, diff_, update_mask_, allowed_;  // background: the scene without the LED
    int64_t frame_no_ = 0;
    TrackState state_ = TrackState::Searching;
    cv::Point2d last_px_{0, 0}, velocity_{0, 0};
    double last_t_ = 0;
    bool have_velocity_ = false;
    int missed_ = 0;
};

}  // namespace gl::vision
