// The camera side of the sim world: every frame job (the twin's LED floor position at the virtual
// time of a camera frame) is rendered by the virtual camera, tracked by the real vision pipeline
// (ArenaTracker, given the camera's intrinsics as after `gaitlab calibrate-camera`), shown to
// the on_frame callback and pushed into the pose queue. Threaded, the frames go through a
// bounded queue (kDepth frames, in order) to a vision thread, so the physics runs at most kDepth
// frames ahead and the samples are those of the inline pipeline for a given seed.
//
// Threads: submit() from the loop thread; the frame work on the vision thread (threaded) or
// inside submit() on the loop thread (inline), so the camera, the tracker and the callback are
// used by one thread at a time; halt() from any thread (SimWorld's failure path); on_frame(),
// start() and join() from the owner (SimWorld before start(), start(), stop()); counts() from
// any thread. The job queue, the halt flag and the frame counts are guarded by m_; cv_ signals
// a job queued, a job done, or the halt.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "simworld/pose_queue.h"
#include "simworld/sim_stats.h"
#include "simworld/sim_world.h"

namespace gl::vision {
struct ArenaSpec;
class ArenaTracker;
class VirtualCamera;
}  // namespace gl::vision

namespace gl::simworld {

struct FrameJob {
    double t_s;          // virtual time of the frame
    double x_mm, y_mm;   // the twin's LED on the floor, arena frame
    bool blank = false;  // the camera gave no frame (a camera fault): nothing rendered, the
                         // pose queue only told the time (PoseQueue::skip), in order
};

class VisionPipeline {
public:
    using FailFn = std::function<void(const std::string& why)>;
    static constexpr std::size_t kDepth = 4;

    // Throws std::invalid_argument on bad camera options. fail: called on the vision thread
    // with the text of what it threw (the frame work inline throws out of submit() instead).
    VisionPipeline(const vision::ArenaSpec& arena, const SimCameraOptions& camera, unsigned seed, bool threaded,
                   PoseQueue& poses, FailFn fail);
    ~VisionPipeline();  // join()
    VisionPipeline(const VisionPipeline&) = delete;
    VisionPipeline& operator=(const VisionPipeline&) = delete;

    double frame_period_s() const { return frame_period_s_; }
    bool threaded() const { return threaded_; }
    void on_frame(std::function<void(const FrameRecord&)> cb) { frame_cb_ = std::move(cb); }

    void start();  // threaded: starts the vision thread
    // Hands one frame over; returns the wall seconds the loop spent on it (inline: the render
    // and track; threaded: waiting for room in a full queue).
    double submit(const FrameJob& job);
    void halt();  // no more waiting for room; the vision thread ends once the queue is empty
    void join();  // halt(), then the frames already queued are processed and the thread joined
    VisionCounts counts() const;

private:
    struct FrameCost {
        double render_s, track_s;
        bool valid;
    };
    FrameCost process(const FrameJob& job);
    void count(const FrameCost& c);  // m_ held
    void thread_main();

    const bool threaded_;
    PoseQueue& poses_;
    FailFn fail_;
    std::unique_ptr<vision::VirtualCamera> camera_;
    std::unique_ptr<vision::ArenaTracker> tracker_;
    double frame_period_s_ = 0;
    bool first_frame_ = true;
    std::function<void(const FrameRecord&)> frame_cb_;
    std::thread thread_;

    mutable std::mutex m_;
    std::condition_variable cv_;
    std::deque<FrameJob> jobs_;  // threaded: the queued frames, the one in work included
    bool halted_ = false;
    VisionCounts counts_;
};

}  // namespace gl::simworld
