// Where frames come from: a V4L2 webcam (/dev/videoN or an index), a video file, an image
// sequence (printf pattern such as frames/%04d.png) or `sim` (the virtual camera following a
// scripted LED path). Every frame carries its own timestamp.
#pragma once
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vision/arena_spec.h"
#include "vision/camera_model.h"
#include "vision/virtual_camera.h"

namespace gl::vision {

struct Frame {
    cv::Mat image;
    double t_s = 0;     // capture time: since the source was opened (camera) or media time (files)
    int64_t index = 0;  // frame number from the source (gaps = frames the source dropped)
    RenderTruth truth;  // sim only: ground truth
};

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // False at the end of a file/sequence or when a camera stops delivering.
    virtual bool read(Frame& out) = 0;
    virtual std::string name() const = 0;
    virtual bool is_live() const { return false; }
    virtual double nominal_fps() const = 0;
    // The source's true intrinsics when known (the virtual camera).
    virtual std::optional<Intrinsics> known_intrinsics() const { return std::nullopt; }
    // A live source's clock, in the time base of its frames' t_s; NaN for files and the sim
    // source (their time is media time).
    virtual double now_s() const { return NAN; }
    // Settings the device refused (a live camera's set() returning false or not sticking).
    std::vector<std::string> warnings;
};

struct CameraSettings {
    int width = 640, height = 480;
    double fps = 30;
    bool mjpg = true;
    double exposure = -1;  // V4L2 exposure_absolute units (100 us); < 0 leaves auto exposure on
    int buffer_size = 1;   // driver buffers: 1 keeps latency to one frame
};

// A path the LED follows in the `sim` source (and in tests): arena mm at time t.
using LedPath = std::function<cv::Point2d(double t_s)>;
// A figure-of-eight over most of the arena in `period_s`.
LedPath demo_led_path(const ArenaSpec& arena, double period_s = 12);

struct SimSettings {
    VirtualCameraConfig camera;
    double duration_s = 10;
    double fps = 30;
    double jitter_s = 0.002;  // timestamp jitter (sigma) around the nominal frame period
    double frame_drop_probability = 0;
    LedPath path;  // default: demo_led_path
};

class SimFrameSource : public FrameSource {
public:
    SimFrameSource(const ArenaSpec& arena, const SimSettings& s);
    bool read(Frame& out) override;
    std::string name() const override { return "sim"; }
    double nominal_fps() const override { return s_.fps; }
    std::optional<Intrinsics> known_intrinsics() const override { return s_.camera.intrinsics; }
    VirtualCamera& camera() { return cam_; }

private:
    SimSettings s_;
    VirtualCamera cam_;
    int64_t k_ = 0;
    std::mt19937 rng_;
};

// Opens `spec` (see above). Throws std::runtime_error naming the device or file when it does
// not exist or cannot be opened/decoded.
std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, const CameraSettings& cam = {},
                                               const ArenaSpec* arena = nullptr, const SimSettings* sim = nullptr);

}  // namespace gl::vision
