// PoseStream over a capture thread: frames from a camera, file or the virtual camera go through
// the ArenaTracker; next() returns one sample per frame once the arena is calibrated (samples
// are invalid while the LED is lost). Frames the source dropped (gaps in its frame numbers, up
// to a second's worth) come out as invalid samples with reason camera_gap, in order.
#pragma once
#include <deque>
#include <memory>

#include "vision/arena_tracker.h"
#include "vision/capture_thread.h"
#include "vision/pose_stream.h"

namespace gl::vision {

class CapturePoseStream : public PoseStream {
public:
    // If cfg has no intrinsics and the source knows its own (sim), those are used.
    CapturePoseStream(std::unique_ptr<FrameSource> src, const ArenaSpec& arena, ArenaTrackerConfig cfg = {});
    bool next(PoseSample& out, double timeout_s) override;
    void flush() override;
    // dropped: the source's gaps and the frames the capture queue discarded; late: frames of a
    // live source the tracker took more than two frame periods after the driver handed them over.
    FrameCounts frame_counts() const override;
    double now_s() const override { return capture_.source().now_s(); }

    const ArenaTracker& tracker() const { return tracker_; }
    // ArenaTracker::expect_led_at (call before the first next()).
    void expect_led_at(double x_mm, double y_mm) { tracker_.expect_led_at(x_mm, y_mm); }
    CaptureStats stats() const { return capture_.stats(); }
    // The frame behind the last sample (for a live view).
    const Frame& last_frame() const { return last_; }

private:
    static ArenaTrackerConfig with_source_intrinsics(ArenaTrackerConfig cfg, const FrameSource& src);
    ArenaTracker tracker_;
    CaptureThread capture_;
    Frame last_;
    int64_t last_index_ = -1;
    double last_t_ = 0;
    int64_t late_ = 0;
    std::deque<PoseSample> pending_;  // camera_gap samples, then the frame's own sample
};

}  // namespace gl::vision
