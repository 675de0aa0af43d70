// Runs a FrameSource in its own thread so a slow consumer never stalls the capture (and a slow
// capture never blocks the tracker beyond the wait it asks for). Live sources keep only the
// newest frames: when the queue is full the oldest is dropped and counted. File sources are
// never dropped: the reader waits for the consumer instead.
#pragma once
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "vision/frame_source.h"

namespace gl::vision {

struct CaptureStats {
    int64_t captured = 0;        // frames read from the source
    int64_t dropped_queue = 0;   // dropped here because the consumer was behind
    int64_t dropped_source = 0;  // gaps in the source's frame numbers (driver/camera drops)
    int64_t delivered = 0;
};

class CaptureThread {
public:
    explicit CaptureThread(std::unique_ptr<FrameSource> src, size_t queue_capacity = 2);
    ~CaptureThread();
    CaptureThread(const CaptureThread&) = delete;
    CaptureThread& operator=(const CaptureThread&) = delete;

    // Waits up to timeout_s for a frame. False on timeout or once the source has ended and the
    // queue is empty. Rethrows (as std::runtime_error) an error the source raised.
    bool pop(Frame& out, double timeout_s);
    void flush();
    bool ended() const;
    CaptureStats stats() const;
    const FrameSource& source() const { return *src_; }

private:
    void run();

    std::unique_ptr<FrameSource> src_;
    size_t capacity_;
    mutable std::mutex m_;
    std::condition_variable cv_;
    std::deque<Frame> q_;
    bool ended_ = false;
    std::string error_;
    CaptureStats stats_;
    int64_t last_index_ = -1;
    std::atomic<bool> stop_{false};
    std::thread th_;
};

}  // namespace gl::vision
