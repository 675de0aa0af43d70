// The sim world's PoseStream: the tracked samples on their way from the vision side to the host,
// with timeouts in virtual time. Each frame is delivered when the camera would hand it over
// (FrameDelivery: its exposure plus the camera's latency) and its sample carries that time.
// next() returns the oldest sample delivered by now; without one it returns false once the
// clock has passed now + timeout and the vision has processed a frame delivered later than
// that (frames are processed in order; camera off: once the clock has passed it), when the
// world has not started, or after close() (at once, so no caller waits on a stopped world).
// flush() drops the samples delivered before it. At most max_queued samples are kept (a host
// not reading loses the oldest).
// A camera fault: skip() marks a frame time with no frame (a stopped camera: next() then times
// out in virtual time as without a sample; when frames come again within a second, the missing
// ones come first as invalid samples with reason camera_gap, as vision::CapturePoseStream gives
// a webcam's dropped frames); fail() is a capture that failed (next() returns
// false at once, queued samples are dropped) until reopen() succeeds, which it does once the
// clock has reached the time fail() gave.
//
// Threads: push() from the vision side (the vision thread, or the loop thread when the vision
// runs inline); clock_moved() from the loop thread (camera off); next() and flush() from host
// threads (in lock-step mode everything runs on the one host thread); open() and close() from SimWorld's start(), stop() and failure path; dropped() from
// stats(); skip() from the vision side, fail() from the loop thread, reopen(), failed() and
// reopen_times() from any thread. All the state is guarded by m_; cv_ wakes next() for a new sample, a moved clock or
// the end of the stream.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <mutex>
#include <vector>

#include "link/link_driver.h"
#include "simworld/frame_delivery.h"
#include "simworld/virtual_clock.h"
#include "vision/pose_stream.h"

namespace gl::simworld {

class PoseQueue final : public vision::PoseStream {
public:
    // camera: frames will come (false: next() waits for the clock instead).
    PoseQueue(const VirtualClock& clock, bool camera, std::size_t max_queued, FrameDelivery delivery);

    bool next(vision::PoseSample& out, double timeout_s) override;
    void flush() override;
    // dropped: frames a stopped camera did not give (skip()) and samples lost to max_queued;
    // late: frames FrameDelivery held up.
    vision::FrameCounts frame_counts() const override;
    double now_s() const override { return clock_.now_s(); }
    double latency_s() const { return delivery_.latency_s(); }  // the camera's delivery delay

    // The sample of the frame exposed at virtual time t_s (frames come in order).
    void push(double t_s, const vision::PoseSample& sample);
    // Camera off: lets a waiting next() compare the clock with its deadline.
    void clock_moved();
    // Lock-step mode: next() waits by running the world through the driver (on the calling
    // thread) instead of waiting for the loop thread. Set before open().
    void drive_with(link::LinkDriver* driver) { driver_ = driver; }
    void open();               // the world started: next() may wait for samples
    void close();              // the world stopped or failed: next() returns what is queued, then false
    uint64_t dropped() const;  // samples lost to the max_queued limit

    void skip(double t_s);             // the frame of virtual time t_s did not come
    void fail(double reopen_after_s);  // the capture failed; reopen() works from that virtual time
    bool failed() const;
    bool reopen();                             // true: the capture works (again); false: still gone
    std::vector<double> reopen_times() const;  // virtual times of the successful reopens

private:
    static constexpr double kNever = -std::numeric_limits<double>::infinity();
    bool ready(double deadline) const;  // m_ held: next() need not wait longer

    link::LinkDriver* driver_ = nullptr;

    const VirtualClock& clock_;
    const bool camera_;
    const std::size_t max_queued_;
    mutable std::mutex m_;
    std::condition_variable cv_;
    FrameDelivery delivery_;
    std::deque<vision::PoseSample> samples_;  // t_s: the delivery time, in order
    double flush_t_ = kNever;                 // samples delivered before this virtual time are dropped
    double done_t_ = kNever;                  // delivery time of the last frame processed
    int64_t skipped_ = 0, late_ = 0;
    std::vector<double> gap_;  // delivery times of the frames skipped since the last push()
    bool open_ = false, closed_ = false;
    uint64_t dropped_ = 0;
    bool failed_ = false;
    double reopen_after_ = 0;
    std::vector<double> reopens_;
};

}  // namespace gl::simworld
