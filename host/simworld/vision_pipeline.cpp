#include "simworld/vision_pipeline.h"

#include <chrono>
#include <stdexcept>

#include "vision/arena_spec.h"
#include "vision/arena_tracker.h"
#include "vision/virtual_camera.h"

namespace gl::simworld {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

vision::VirtualCameraConfig camera_config(const SimCameraOptions& c, unsigned seed, bool threaded) {
    if (c.width < 64 || c.height < 48)
        throw std::invalid_argument("SimCameraOptions: width x height must be >= 64 x 48");
    if (!(c.fps > 0 && c.fps <= 1000)) throw std::invalid_argument("SimCameraOptions.fps must be in (0, 1000]");
    vision::VirtualCameraConfig vc;
    vc.intrinsics = vc.intrinsics.scaled_to({c.width, c.height});
    if (!c.distortion) vc.intrinsics.dist = cv::Mat::zeros(1, 5, CV_64F);
    vc.noise_sigma = c.noise_sigma;
    vc.dropout_probability = c.dropout_probability;
    vc.seed = seed;
    if (c.random_led_look) vc.set_led_look(vision::random_led_look(seed, c.width));
    vc.noise_pool_frames = c.noise_pool_frames;
    // Inline, the next frame's noise can be drawn on a second core while the physics runs; on
    // the vision thread the physics already has the other core.
    vc.noise_ahead = c.noise_ahead && !threaded;
    return vc;
}

}  // namespace

VisionPipeline::VisionPipeline(const vision::ArenaSpec& arena, const SimCameraOptions& camera, unsigned seed,
                               bool threaded, PoseQueue& poses, FailFn fail)
    : threaded_(threaded), poses_(poses), fail_(std::move(fail)) {
    const vision::VirtualCameraConfig vc = camera_config(camera, seed, threaded);
    camera_ = std::make_unique<vision::VirtualCamera>(arena, vc);
    vision::ArenaTrackerConfig tc;
    tc.intrinsics = vc.intrinsics;  // a calibrated camera (gaitlab calibrate-camera)
    tracker_ = std::make_unique<vision::ArenaTracker>(arena, tc);
    frame_period_s_ = 1.0 / camera.fps;
}

VisionPipeline::~VisionPipeline() { join(); }

void VisionPipeline::start() {
    if (threaded_) thread_ = std::thread([this] { thread_main(); });
}

VisionPipeline::FrameCost VisionPipeline::process(const FrameJob& j) {
    const auto t0 = Clock::now();
    // The world knows where it stood the robot: the tracker's first lock is the LED there (as a
    // session's start pose tells a real tracker).
    if (first_frame_) tracker_->expect_led_at(j.x_mm, j.y_mm);
    first_frame_ = false;
    cv::Mat img = camera_->render(j.x_mm, j.y_mm, j.t_s);
    const auto t1 = Clock::now();
    const vision::PoseSample s = tracker_->process(img, j.t_s);
    const auto t2 = Clock::now();
    if (frame_cb_) frame_cb_(FrameRecord{j.t_s, s, j.x_mm, j.y_mm});
    poses_.push(j.t_s, s);
    return {seconds(t1 - t0), seconds(t2 - t1), s.valid};
}

void VisionPipeline::count(const FrameCost& c) {
    counts_.render_s += c.render_s;
    counts_.track_s += c.track_s;
    ++counts_.frames;
    if (c.valid) ++counts_.valid_samples;
}

double VisionPipeline::submit(const FrameJob& job) {
    const auto t0 = Clock::now();
    if (!threaded_) {
        if (job.blank) {
            poses_.skip(job.t_s);
            return seconds(Clock::now() - t0);
        }
        const FrameCost c = process(job);
        std::lock_guard l(m_);
        count(c);
        return seconds(Clock::now() - t0);
    }
    std::unique_lock l(m_);
    double waited = 0;
    if (jobs_.size() >= kDepth) {
        cv_.wait(l, [&] { return jobs_.size() < kDepth || halted_; });
        waited = seconds(Clock::now() - t0);
    }
    jobs_.push_back(job);
    cv_.notify_all();
    return waited;
}

void VisionPipeline::thread_main() {
    try {
        for (;;) {
            FrameJob j;
            {
                std::unique_lock l(m_);
                cv_.wait(l, [&] { return !jobs_.empty() || halted_; });
                if (jobs_.empty()) return;
                j = jobs_.front();
            }
            if (j.blank) poses_.skip(j.t_s);
            const FrameCost c = j.blank ? FrameCost{} : process(j);
            {
                std::lock_guard l(m_);
                jobs_.pop_front();
                if (!j.blank) count(c);
            }
            cv_.notify_all();
        }
    } catch (const std::exception& e) {
        fail_(std::string("vision: ") + e.what());
    }
}

void VisionPipeline::halt() {
    {
        std::lock_guard l(m_);
        halted_ = true;
    }
    cv_.notify_all();
}

void VisionPipeline::join() {
    halt();
    if (thread_.joinable()) thread_.join();
}

VisionCounts VisionPipeline::counts() const {
    std::lock_guard l(m_);
    return counts_;
}

}  // namespace gl::simworld
