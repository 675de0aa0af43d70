// A camera's pose: world (arena) point Pw maps to camera coordinates Pc = R * Pw + t.
#pragma once
#include <opencv2/core.hpp>

namespace gl::vision {

struct CameraPose {
    cv::Matx33d R = cv::Matx33d::eye();
    cv::Vec3d t{0, 0, 0};

    cv::Vec3d centre() const { return -(R.t() * t); }
    cv::Vec3d rvec() const;
    static CameraPose from_rvec_tvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec);
    // A camera at distance `distance_mm` from `target` (on the floor), looking at it straight
    // down and then tilted by `tilt_deg` about the image x axis; image x runs along arena +x.
    static CameraPose looking_down(const cv::Vec3d& target, double distance_mm, double tilt_deg, double roll_deg = 0);
};

}  // namespace gl::vision
