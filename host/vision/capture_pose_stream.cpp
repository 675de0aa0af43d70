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
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
        double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        Frame f;
        if (!capture_.pop(f, std::max(0.0, left))) return false;
        out = tracker_.process(f.image, f.t_s);
        last_ = std::move(f);
        // Frames spent calibrating the arena yield no sample.
        if (tracker_.calibrated()) return true;
    }
}

void CapturePoseStream::flush() { capture_.flush(); }

}  // namespace gl::vision
