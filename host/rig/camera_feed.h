// The webcam's pose stream, reopenable: a camera that stopped delivering (unplugged, a driver
// hiccup) is closed and opened again by the fault handling (trainer/rig_probe.h) without the
// trainer's reference to its PoseStream changing.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include "vision/pose_stream.h"

namespace gl::rig {

class CameraFeed final : public vision::PoseStream {
public:
    using Open = std::function<std::unique_ptr<vision::PoseStream>()>;
    // Opens at once (throws what open throws: the camera must be there at the start).
    explicit CameraFeed(Open open);
    bool next(vision::PoseSample& out, double timeout_s) override;
    void flush() override;
    // Summed over every stream opened so far; the time base is the open stream's.
    vision::FrameCounts frame_counts() const override;
    double now_s() const override;
    // Closes and opens again; false with why when it cannot be opened (then next() has nothing).
    bool reopen(std::string& why);
    int reopens() const { return reopens_; }

private:
    Open open_;
    std::unique_ptr<vision::PoseStream> inner_;
    int reopens_ = 0;
    vision::FrameCounts closed_;  // the counts of the streams closed by reopen()
};

}  // namespace gl::rig
