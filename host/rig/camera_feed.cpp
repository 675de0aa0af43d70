#include "rig/camera_feed.h"
#include <cmath>
#include <stdexcept>

namespace gl::rig {

CameraFeed::CameraFeed(Open open) : open_(std::move(open)), inner_(open_()) {}

bool CameraFeed::next(vision::PoseSample& out, double timeout_s) { return inner_ && inner_->next(out, timeout_s); }

void CameraFeed::flush() {
    if (inner_) inner_->flush();
}

vision::FrameCounts CameraFeed::frame_counts() const {
    vision::FrameCounts c = closed_;
    if (inner_) {
        const vision::FrameCounts open = inner_->frame_counts();
        c.dropped += open.dropped;
        c.late += open.late;
    }
    return c;
}

double CameraFeed::now_s() const { return inner_ ? inner_->now_s() : NAN; }

bool CameraFeed::reopen(std::string& why) {
    ++reopens_;
    closed_ = frame_counts();
    inner_.reset();  // the device is released before it is opened again
    try {
        inner_ = open_();
        return true;
    } catch (const std::exception& e) {
        why = e.what();
        return false;
    }
}

}  // namespace gl::rig
