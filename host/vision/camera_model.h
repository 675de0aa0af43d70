// Camera intrinsics and lens distortion, stored as OpenCV's calibration sample writes them:
// a FileStorage YAML with `camera_matrix` (3x3) and `distortion_coefficients` (1x5 or more),
// plus `image_width`, `image_height` and `avg_reprojection_error`.
#pragma once
#include <opencv2/core.hpp>
#include <string>

namespace gl::vision {

struct Intrinsics {
    cv::Matx33d K = cv::Matx33d::eye();
    cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);  // k1 k2 p1 p2 k3 [k4 k5 k6 ...]
    cv::Size image_size{640, 480};
    double rms_px = 0;  // calibration RMS reprojection error (0 when not calibrated)

    // A plausible webcam model for when no intrinsics file is given: principal point at the
    // centre, no distortion, horizontal field of view `hfov_deg`.
    static Intrinsics nominal(cv::Size size, double hfov_deg = 60);
    // Same camera at another resolution (scales focal lengths and principal point).
    Intrinsics scaled_to(cv::Size size) const;
};

// Throws std::runtime_error naming the file and the missing/bad key.
Intrinsics load_intrinsics(const std::string& path);
void save_intrinsics(const std::string& path, const Intrinsics& in, int n_frames = 0);

}  // namespace gl::vision
