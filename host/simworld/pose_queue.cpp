#include "simworld/pose_queue.h"

#include <algorithm>
#include <chrono>

namespace gl::simworld {

PoseQueue::PoseQueue(const VirtualClock& clock, bool camera, std::size_t max_queued)
    : clock_(clock), camera_(camera), max_queued_(max_queued) {}

bool PoseQueue::ready(double deadline) const {
    return !samples_.empty() || closed_ || !open_ || failed_ ||
           (camera_ ? done_t_ >= deadline : clock_.now_s() >= deadline);
}

bool PoseQueue::next(vision::PoseSample& out, double timeout_s) {
    std::unique_lock l(m_);
    const double deadline = clock_.now_s() + std::max(0.0, timeout_s);
    if (driver_ && !ready(deadline)) {
        l.unlock();
        // With a camera the answer comes with the first frame past the deadline.
        driver_->run_until(camera_ ? deadline + 1.0 : deadline, [&] {
            std::lock_guard g(m_);
            return ready(deadline);
        });
        l.lock();
        if (!ready(deadline)) return false;  // the world stopped
    }
    for (;;) {
        if (!samples_.empty()) {
            out = samples_.front();
            samples_.pop_front();
            return true;
        }
        if (closed_ || !open_ || failed_) return false;
        // No sample will come for times up to the deadline once the vision has done a frame
        // past it (frames are processed in order); without a camera, once the clock passed it.
        if (camera_ ? done_t_ >= deadline : clock_.now_s() >= deadline) return false;
        cv_.wait_for(l, std::chrono::milliseconds(20));
    }
}

void PoseQueue::flush() {
    std::lock_guard l(m_);
    samples_.clear();
    flush_t_ = clock_.now_s();  // frames in flight that were taken before now are dropped too
}

void PoseQueue::push(double t_s, const vision::PoseSample& sample) {
    std::lock_guard l(m_);
    if (t_s >= flush_t_ && !failed_) {
        samples_.push_back(sample);
        while (samples_.size() > max_queued_) {
            samples_.pop_front();
            ++dropped_;
        }
    }
    done_t_ = t_s;
    cv_.notify_all();
}

void PoseQueue::clock_moved() { cv_.notify_all(); }

void PoseQueue::open() {
    std::lock_guard l(m_);
    open_ = true;
}

void PoseQueue::close() {
    {
        std::lock_guard l(m_);
        closed_ = true;
    }
    cv_.notify_all();
}

void PoseQueue::skip(double t_s) {
    {
        std::lock_guard l(m_);
        done_t_ = t_s;
    }
    cv_.notify_all();
}

void PoseQueue::fail(double reopen_after_s) {
    {
        std::lock_guard l(m_);
        failed_ = true;
        reopen_after_ = reopen_after_s;
        samples_.clear();
    }
    cv_.notify_all();
}

bool PoseQueue::failed() const {
    std::lock_guard l(m_);
    return failed_;
}

bool PoseQueue::reopen() {
    std::lock_guard l(m_);
    if (!failed_) return true;
    const double now = clock_.now_s();
    if (now < reopen_after_) return false;
    failed_ = false;
    flush_t_ = now;  // a reopened capture starts with new frames
    reopens_.push_back(now);
    return true;
}

std::vector<double> PoseQueue::reopen_times() const {
    std::lock_guard l(m_);
    return reopens_;
}

uint64_t PoseQueue::dropped() const {
    std::lock_guard l(m_);
    return dropped_;
}

}  // namespace gl::simworld
