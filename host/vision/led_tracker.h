// The IR LED tracker: finds the LED in a grey frame at sub-pixel accuracy and follows it with a
// region of interest. Gating by size (a broad reflection is rejected), brightness (a dim glint
// is rejected) and plausible motion (a second bright spot away from the predicted position is
// rejected); when the LED is not found for a few frames the tracker declares itself lost and
// searches the whole frame, re-acquiring only where the LED could have moved since.
#pragma once
#include <opencv2/core.hpp>

#include "vision/blob_measure.h"

namespace gl::vision {

enum class TrackState {
    Searching,  // never locked (or reset): full-frame search, no motion constraint
    Tracking,   // locked, measured in this frame
    Coasting,   // locked but missed in the last frame(s): searching a grown ROI
    Lost,       // missed more than max_coast_frames: full-frame search with a motion bound
};
const char* to_string(TrackState s);

struct LedTrackerConfig {
    int measure_half_window = 5;  // centroid window (11x11): >= 3.5 sigma of the LED spot
    double min_contrast = 40;     // grey levels above the local background
    int min_area = 2;             // pixels above half the contrast: rejects hot pixels...
    int max_area = 25;            // ...and broad reflections (the LED at sigma 1.4 px: ~8)
    double max_edge_fraction = 0.3;
    double max_speed_px_s = 600;  // plausible LED image speed
    double roi_margin_px = 10;
    int max_coast_frames = 5;
    size_t max_candidates = 8;
    int background_interval = 8;       // frames between background model updates
    double background_alpha = 0.3;     // weight of the new frame in an update
    int background_exclusion_px = 12;  // radius kept out of the update around the LED
};

struct LedObservation {
    bool valid = false;
    cv::Point2d px{0, 0};  // distorted pixel coordinates
    double t_s = 0;
    TrackState state = TrackState::Searching;
    BlobMeasurement blob;
    int rejected = 0;  // candidates the gates turned down in this frame
};

class LedTracker {
public:
    explicit LedTracker(const LedTrackerConfig& cfg = {});
    // `grey` must be CV_8UC1. Timestamps must not go backwards.
    LedObservation update(const cv::Mat& grey, double t_s);
    TrackState state() const { return state_; }
    void reset();  // forgets the lock (keeps the background model)
    const cv::Mat& background() const { return bg_; }
    // Only spots where `mask` (CV_8UC1, frame size) is non-zero are candidates: the image of the
    // arena at LED height, so tags and lamps outside the arena never look like the LED. Empty: all.
    void set_search_mask(const cv::Mat& mask) { mask_ = mask; }
    const LedTrackerConfig& config() const { return cfg_; }

private:
    bool passes_gates(const BlobMeasurement& m) const;
    cv::Point2d predict(double t_s) const;

    LedTrackerConfig cfg_;
    cv::Mat mask_;
    void update_background(const cv::Mat& grey);
    cv::Mat bg_, bg_valid_, update_mask_;  // background model: the scene without the LED
    int64_t frame_no_ = 0;
    TrackState state_ = TrackState::Searching;
    cv::Point2d last_px_{0, 0}, velocity_{0, 0};
    double last_t_ = 0;
    bool have_velocity_ = false;
    int missed_ = 0;
};

}  // namespace gl::vision
