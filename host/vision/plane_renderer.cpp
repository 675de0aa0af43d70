#include "vision/plane_renderer.h"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace gl::vision {

cv::Vec3d CameraPose::rvec() const {
    cv::Vec3d r;
    cv::Rodrigues(cv::Mat(R), r);
    return r;
}

CameraPose CameraPose::from_rvec_tvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
    CameraPose p;
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    p.R = cv::Matx33d(R);
    p.t = tvec;
    return p;
}

CameraPose CameraPose::looking_down(const cv::Vec3d& target, double distance_mm, double tilt_deg, double roll_deg) {
    // Camera axes in world coordinates when looking straight down: x_c = +x, y_c = -y, z_c = -z.
    cv::Matx33d Rcw(1, 0, 0, 0, -1, 0, 0, 0, -1);
    double a = tilt_deg * CV_PI / 180, b = roll_deg * CV_PI / 180;
    cv::Matx33d tilt(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a));
    cv::Matx33d roll(std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b), 0, 0, 0, 1);
    Rcw = Rcw * tilt * roll;
    cv::Vec3d z_world = Rcw * cv::Vec3d(0, 0, 1);
    cv::Vec3d C = target - distance_mm * z_world;
    CameraPose p;
    p.R = Rcw.t();
    p.t = -(p.R * C);
    return p;
}

cv::Mat render_floor(const Intrinsics& intr, const CameraPose& pose, const FloorShader& shade, int ss, float sky) {
    const int W = intr.image_size.width, H = intr.image_size.height;
    // Floor coordinates at every pixel corner (u = i - 0.5, v = j - 0.5), from the exact
    // iterative inverse of the distortion model.
    std::vector<cv::Point2d> corners;
    corners.reserve(size_t(W + 1) * (H + 1));
    for (int j = 0; j <= H; ++j)
        for (int i = 0; i <= W; ++i) corners.emplace_back(i - 0.5, j - 0.5);
    std::vector<cv::Point2d> norm;
    cv::undistortPoints(corners, norm, cv::Mat(intr.K), intr.dist, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
    const cv::Matx33d Rt = pose.R.t();
    const cv::Vec3d C = pose.centre();
    const double nan = std::nan("");
    std::vector<cv::Point2d> floor(norm.size());
    for (size_t k = 0; k < norm.size(); ++k) {
        cv::Vec3d d = Rt * cv::Vec3d(norm[k].x, norm[k].y, 1);
        // The plane is seen from either side (the arena from above, a chessboard from below).
        double s = std::fabs(d[2]) > 1e-12 ? -C[2] / d[2] : -1;
        if (s <= 0) {
            floor[k] = {nan, nan};
            continue;
        }
        floor[k] = {C[0] + s * d[0], C[1] + s * d[1]};
    }
    cv::Mat img(H, W, CV_32F);
    for (int j = 0; j < H; ++j) {
        float* row = img.ptr<float>(j);
        for (int i = 0; i < W; ++i) {
            const cv::Point2d& p00 = floor[size_t(j) * (W + 1) + i];
            const cv::Point2d& p10 = floor[size_t(j) * (W + 1) + i + 1];
            const cv::Point2d& p01 = floor[size_t(j + 1) * (W + 1) + i];
            const cv::Point2d& p11 = floor[size_t(j + 1) * (W + 1) + i + 1];
            if (std::isnan(p00.x) || std::isnan(p11.x) || std::isnan(p10.x) || std::isnan(p01.x)) {
                row[i] = sky;
                continue;
            }
            auto at = [&](double fu, double fv) {
                double x = (1 - fv) * ((1 - fu) * p00.x + fu * p10.x) + fv * ((1 - fu) * p01.x + fu * p11.x);
                double y = (1 - fv) * ((1 - fu) * p00.y + fu * p10.y) + fv * ((1 - fu) * p01.y + fu * p11.y);
                return shade(x, y);
            };
            float c = at(0.5, 0.5);
            float a = at(0, 0), b = at(1, 0), e = at(0, 1), f = at(1, 1);
            // Smooth regions (floor, inside a cell) are shaded once; edges are supersampled.
            if (std::fabs(a - c) + std::fabs(b - c) + std::fabs(e - c) + std::fabs(f - c) < 0.5f) {
                row[i] = c;
                continue;
            }
            double sum = 0;
            for (int sv = 0; sv < ss; ++sv)
                for (int su = 0; su < ss; ++su) sum += at((su + 0.5) / ss, (sv + 0.5) / ss);
            row[i] = float(sum / (ss * ss));
        }
    }
    return img;
}

}  // namespace gl::vision
