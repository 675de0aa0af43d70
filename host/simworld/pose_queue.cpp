#include "simworld/pose_queue.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace gl::simworld {

PoseQueue::PoseQueue(const VirtualClock& clock, bool camera, std::size_t max_queued, FrameDelivery delivery)
    : clock_(clock), camera_(camera), max_queued_(max_queued), delivery_(std::move(delivery)) {}

bool PoseQueue::ready(double deadline) const {
    if (closed_ || !open_ || failed_) return true;
    const double now = clock_.now_s();
    if (!samples_.empty() && samples_.front().t_s <= now) return true;
    // No sample will be delivered by the deadline once the vision has processed a frame
    // delivered after it (frames are processed in order); without a camera, none ever.
    return now >= deadline && (!camera_ || done_t_ >= deadline);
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
        // A stopped world hands over what it has queued.
        if (!samples_.empty() && (closed_ || samples_.front().t_s <= clock_.now_s())) {
            out = samples_.front();
            samples_.pop_front();
            return true;
        }
        if (ready(deadline)) return false;
        cv_.wait_for(l, std::chrono::milliseconds(20));
    }
}

void PoseQueue::flush() {
    std::lock_guard l(m_);
    flush_t_ = clock_.now_s();  // frames delivered before now are dropped, also those still in the vision
    while (!samples_.empty() && samples_.front().t_s < flush_t_) samples_.pop_front();
}

void PoseQueue::push(double t_s, const vision::PoseSample& sample) {
    std::lock_guard l(m_);
    const double delivered = delivery_.deliver_at(t_s);
    const auto second = static_cast<std::size_t>(std::lround(1.0 / delivery_.frame_period_s()));
    if (gap_.size() <= second && !failed_)
        for (double g : gap_)
            if (g >= flush_t_) {
                vision::PoseSample missing;
                missing.t_s = g;
                missing.reason = vision::SampleReason::camera_gap;
                samples_.push_back(missing);
            }
    gap_.clear();
    if (delivered >= flush_t_ && !failed_) {
        if (delivery_.late(t_s, delivered)) ++late_;
        samples_.push_back(sample);
        samples_.back().t_s = delivered;
        while (samples_.size() > max_queued_) {
            samples_.pop_front();
            ++dropped_;
        }
    }
    done_t_ = delivered;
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
        done_t_ = delivery_.deliver_at(t_s);
        ++skipped_;
        gap_.push_back(done_t_);
    }
    cv_.notify_all();
}

void PoseQueue::fail(double reopen_after_s) {
    {
        std::lock_guard l(m_);
        failed_ = true;
        reopen_after_ = reopen_after_s;
        samples_.clear();
        gap_.clear();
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

vision::FrameCounts PoseQueue::frame_counts() const {
    std::lock_guard l(m_);
    return {skipped_ + static_cast<int64_t>(dropped_), late_};
}

uint64_t PoseQueue::dropped() const {
    std::lock_guard l(m_);
    return dropped_;
}

}  // namespace gl::simworld
