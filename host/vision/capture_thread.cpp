#include "vision/capture_thread.h"

#include <chrono>
#include <stdexcept>

namespace gl::vision {

CaptureThread::CaptureThread(std::unique_ptr<FrameSource> src, size_t queue_capacity)
    : src_(std::move(src)), capacity_(std::max<size_t>(1, queue_capacity)) {
    th_ = std::thread([this] { run(); });
}

CaptureThread::~CaptureThread() {
    stop_ = true;
    cv_.notify_all();
    if (th_.joinable()) th_.join();
}

void CaptureThread::run() {
    const bool live = src_->is_live();
    for (;;) {
        if (stop_) break;
        Frame f;
        bool ok = false;
        try {
            ok = src_->read(f);
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> l(m_);
            error_ = e.what();
            ok = false;
        }
        std::unique_lock<std::mutex> l(m_);
        if (!ok) {
            ended_ = true;
            cv_.notify_all();
            return;
        }
        ++stats_.captured;
        if (last_index_ >= 0 && f.index > last_index_ + 1) stats_.dropped_source += f.index - last_index_ - 1;
        last_index_ = f.index;
        if (live) {
            while (q_.size() >= capacity_) {
                q_.pop_front();
                ++stats_.dropped_queue;
            }
        } else {
            cv_.wait(l, [&] { return q_.size() < capacity_ || stop_; });
            if (stop_) return;
        }
        q_.push_back(std::move(f));
        cv_.notify_all();
    }
}

bool CaptureThread::pop(Frame& out, double timeout_s) {
    std::unique_lock<std::mutex> l(m_);
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
    cv_.wait_until(l, std::chrono::time_point_cast<std::chrono::steady_clock::duration>(deadline),
                   [&] { return !q_.empty() || ended_; });
    if (q_.empty()) {
        if (ended_ && !error_.empty()) throw std::runtime_error(src_->name() + ": " + error_);
        return false;
    }
    out = std::move(q_.front());
    q_.pop_front();
    ++stats_.delivered;
    cv_.notify_all();
    return true;
}

void CaptureThread::flush() {
    std::lock_guard<std::mutex> l(m_);
    q_.clear();
    cv_.notify_all();
}

bool CaptureThread::ended() const {
    std::lock_guard<std::mutex> l(m_);
    return ended_ && q_.empty();
}

CaptureStats CaptureThread::stats() const {
    std::lock_guard<std::mutex> l(m_);
    return stats_;
}

}  // namespace gl::vision
