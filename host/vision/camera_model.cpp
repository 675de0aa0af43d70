#include "vision/camera_model.h"

#include <cmath>
#include <ctime>
#include <stdexcept>

namespace gl::vision {

Intrinsics Intrinsics::nominal(cv::Size size, double hfov_deg) {
    Intrinsics in;
    double f = size.width / 2.0 / std::tan(hfov_deg * CV_PI / 360.0);
    in.K = cv::Matx33d(f, 0, (size.width - 1) / 2.0, 0, f, (size.height - 1) / 2.0, 0, 0, 1);
    in.image_size = size;
    return in;
}

Intrinsics Intrinsics::scaled_to(cv::Size size) const {
    if (size == image_size) return *this;
    Intrinsics out = *this;
    double sx = double(size.width) / image_size.width, sy = double(size.height) / image_size.height;
    out.K(0, 0) *= sx;
    out.K(0, 2) = (K(0, 2) + 0.5) * sx - 0.5;
    out.K(1, 1) *= sy;
    out.K(1, 2) = (K(1, 2) + 0.5) * sy - 0.5;
    out.image_size = size;
    return out;
}

Intrinsics load_intrinsics(const std::string& path) {
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::READ)) throw std::runtime_error("");
    } catch (const std::exception&) {
        throw std::runtime_error("cannot read intrinsics file '" + path + "' (OpenCV FileStorage YAML expected)");
    }
    Intrinsics in;
    cv::Mat K, d;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> d;
    if (K.empty()) throw std::runtime_error(path + ": missing key 'camera_matrix'");
    if (K.rows != 3 || K.cols != 3) throw std::runtime_error(path + ": key 'camera_matrix' must be a 3x3 matrix");
    if (d.empty()) throw std::runtime_error(path + ": missing key 'distortion_coefficients'");
    if (d.total() < 4) throw std::runtime_error(path + ": key 'distortion_coefficients' needs at least 4 values");
    K.convertTo(K, CV_64F);
    in.K = cv::Matx33d(K);
    if (!(in.K(0, 0) > 0 && in.K(1, 1) > 0))
        throw std::runtime_error(path + ": key 'camera_matrix' has non-positive focal length");
    d.reshape(1, 1).convertTo(in.dist, CV_64F);
    int w = 0, h = 0;
    fs["image_width"] >> w;
    fs["image_height"] >> h;
    if (w > 0 && h > 0) in.image_size = cv::Size(w, h);
    else in.image_size = cv::Size(int(std::lround((in.K(0, 2) + 0.5) * 2)), int(std::lround((in.K(1, 2) + 0.5) * 2)));
    if (!fs["avg_reprojection_error"].empty()) fs["avg_reprojection_error"] >> in.rms_px;
    return in;
}

void save_intrinsics(const std::string& path, const Intrinsics& in, int n_frames) {
    cv::FileStorage fs;
    bool ok = false;
    try {
        ok = fs.open(path, cv::FileStorage::WRITE);
    } catch (const std::exception&) {
    }
    if (!ok) throw std::runtime_error("cannot write intrinsics file '" + path + "'");
    std::time_t now = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&now));  // local time, ISO 8601
    fs << "calibration_time" << buf;
    if (n_frames > 0) fs << "nframes" << n_frames;
    fs << "image_width" << in.image_size.width << "image_height" << in.image_size.height;
    fs << "camera_matrix" << cv::Mat(in.K) << "distortion_coefficients" << in.dist;
    fs << "avg_reprojection_error" << in.rms_px;
}

}  // namespace gl::vision
