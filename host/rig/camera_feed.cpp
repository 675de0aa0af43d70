#include "rig/camera_feed.h"
#include <stdexcept>

namespace gl::rig {

CameraFeed::CameraFeed(Open open) : open_(std::move(open)), inner_(open_()) {}

bool CameraFeed::next(vision::PoseSample& out, double timeout_s) { return inner_ && inner_->next(out, timeout_s); }

void CameraFeed::flush() {
    if (inner_) inner_->flush();
}

bool CameraFeed::reopen(std::string& why) {
    ++reopens_;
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
