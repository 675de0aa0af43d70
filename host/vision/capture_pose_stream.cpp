#include "vision/capture_pose_stream.h"

#include <chrono>

namespace gl::vision {

ArenaTrackerConfig CapturePoseStream::with_source_intrinsics(ArenaTrackerConfig cfg, const FrameSource& src) {
    if (!cfg.intrinsics) cfg.intrinsics = src.known_intrinsics();
    return cfg;
}

CapturePoseStream::CapturePoseStream(std::unique_ptr<FrameSource> src, const ArenaSpec& arena, ArenaTrackerConfig cfg)
    : tracker_(arena, with_source_intrinsics(std::move(cfg), *src)), capture_(std::move(src)) {}

bool CapturePoseStream::next(PoseSample& out, double timeout_s) {
    if (!pending_.empty()) {
        out = pending_.front();
        pending_.pop_front();
        return true;
    }
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
        double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        Frame f;
        if (!capture_.pop(f, std::max(0.0, left))) return false;
        const double fps = capture_.source().nominal_fps();
        if (fps > 0 && capture_.source().now_s() - f.t_s > 2.0 / fps) ++late_;
        const PoseSample s = tracker_.process(f.image, f.t_s);
        const int64_t gap = last_index_ >= 0 ? f.index - last_index_ - 1 : 0;
        if (tracker_.calibrated() && gap > 0 && fps > 0 && gap <= int64_t(fps)) {
            // The dropped frames' slots, evenly between the frames around them.
            for (int64_t k = 1; k <= gap; ++k) {
                PoseSample g;
                g.t_s = last_t_ + (f.t_s - last_t_) * double(k) / double(gap + 1);
                g.reason = SampleReason::camera_gap;
                pending_.push_back(g);
            }
        }
        last_index_ = f.index;
        last_t_ = f.t_s;
        last_ = std::move(f);
        // Frames spent calibrating the arena yield no sample.
        if (!tracker_.calibrated()) continue;
        if (pending_.empty()) {
            out = s;
            return true;
        }
        pending_.push_back(s);
        out = pending_.front();
        pending_.pop_front();
        return true;
    }
}

FrameCounts CapturePoseStream::frame_counts() const {
    const CaptureStats c = capture_.stats();
    return {c.dropped_source + c.dropped_queue, late_};
}

void CapturePoseStream::flush() {
    capture_.flush();
    pending_.clear();
}

}  // namespace gl::vision
