#include "vision/camera_calibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "vision/plane_renderer.h"

namespace gl::vision {

ChessboardCalibrator::ChessboardCalibrator(const ChessboardSpec& spec, double min_motion_px)
    : spec_(spec), min_motion_px_(min_motion_px) {
    if (spec.inner_corners.width < 3 || spec.inner_corners.height < 3 || !(spec.square_mm > 0))
        throw std::invalid_argument("chessboard: need at least 3x3 inner corners and a positive square size");
}

bool ChessboardCalibrator::add_view(const cv::Mat& frame) {
    cv::Mat grey;
    if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    else grey = frame;
    if (image_size_.area() == 0) image_size_ = grey.size();
    if (grey.size() != image_size_) throw std::runtime_error("chessboard: frame size changed during calibration");
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(
            grey, spec_.inner_corners, corners,
            cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK))
        return false;
    cv::cornerSubPix(grey, corners, {11, 11}, {-1, -1},
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 0.001));
    for (const auto& prev : image_points_) {
        double d = 0;
        for (size_t i = 0; i < corners.size(); ++i) d += cv::norm(corners[i] - prev[i]);
        if (d / corners.size() < min_motion_px_) return false;  // nearly the same view again
    }
    image_points_.push_back(corners);
    return true;
}

Intrinsics ChessboardCalibrator::calibrate() const {
    if (views() < 3)
        throw std::runtime_error("camera calibration: only " + std::to_string(views()) +
                                 " chessboard views found, need at least 3 (10-20 recommended)");
    std::vector<cv::Point3f> board;
    for (int j = 0; j < spec_.inner_corners.height; ++j)
        for (int i = 0; i < spec_.inner_corners.width; ++i)
            board.emplace_back(float(i * spec_.square_mm), float(j * spec_.square_mm), 0.f);
    std::vector<std::vector<cv::Point3f>> obj(image_points_.size(), board);
    cv::Mat K, dist;
    std::vector<cv::Mat> rv, tv;
    double rms = cv::calibrateCamera(obj, image_points_, image_size_, K, dist, rv, tv, 0);
    Intrinsics in;
    in.K = cv::Matx33d(K);
    in.dist = dist.reshape(1, 1).clone();
    in.image_size = image_size_;
    in.rms_px = rms;
    return in;
}

cv::Mat render_chessboard(const Intrinsics& intr, const CameraPose& pose, const ChessboardSpec& spec, double noise,
                          unsigned seed) {
    const double s = spec.square_mm;
    // Inner corner (i, j) at (i*s, j*s): squares start one square before the first corner.
    const int nx = spec.inner_corners.width + 1, ny = spec.inner_corners.height + 1;
    FloorShader shade = [=](double x, double y) -> float {
        double u = x / s + 1, v = y / s + 1;
        if (u < -1 || v < -1 || u >= nx + 1 || v >= ny + 1) return 90;  // beyond the paper
        if (u < 0 || v < 0 || u >= nx || v >= ny) return 220;           // white margin
        return ((int(std::floor(u)) + int(std::floor(v))) & 1) ? 220.f : 30.f;
    };
    cv::Mat f = render_floor(intr, pose, shade, 4, 90);
    if (noise > 0) {
        cv::Mat n(f.size(), CV_32F);
        cv::theRNG().state = seed;
        cv::randn(n, 0, noise);
        f += n;
    }
    cv::Mat out;
    f.convertTo(out, CV_8U);
    return out;
}

std::vector<CameraPose> chessboard_demo_poses(const ChessboardSpec& spec, int n) {
    std::vector<CameraPose> poses;
    const double bw = (spec.inner_corners.width - 1) * spec.square_mm,
                 bh = (spec.inner_corners.height - 1) * spec.square_mm;
    for (int k = 0; k < n; ++k) {
        double a = 2 * CV_PI * k / n;
        // Board centre wandering over the view, tilted up to ~35 degrees about varying axes.
        cv::Vec3d rvec(0.55 * std::cos(a), 0.55 * std::sin(a), 0.15 * std::sin(3 * a));
        cv::Matx33d R;
        cv::Rodrigues(rvec, R);
        double dist = 3.2 * bw * (1 + 0.15 * std::cos(2 * a));
        cv::Vec3d centre_cam(0.45 * bw * std::cos(a + 0.7), 0.35 * bh * std::sin(a + 0.7), dist);
        CameraPose p;
        p.R = R;
        p.t = centre_cam - R * cv::Vec3d(bw / 2, bh / 2, 0);
        poses.push_back(p);
    }
    return poses;
}

}  // namespace gl::vision
