#include "vision/arena_calibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace gl::vision {

namespace {

cv::Point2d undistort_one(const Intrinsics& in, cv::Point2d px) {
    std::vector<cv::Point2d> src{px}, dst;
    cv::undistortPoints(src, dst, cv::Mat(in.K), in.dist, cv::noArray(), cv::Mat(in.K),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-12));
    return dst[0];
}

struct Correspondences {
    std::vector<cv::Point3d> world;
    std::vector<cv::Point2d> image;
    std::vector<int> ids;
};

Correspondences match(const std::vector<TagDetection>& tags, const ArenaSpec& arena) {
    Correspondences c;
    for (const auto& d : tags) {
        const TagSpec* t = arena.find_tag(d.id);
        if (!t) continue;
        auto w = t->corners();
        for (int k = 0; k < 4; ++k) {
            c.world.emplace_back(w[size_t(k)][0], w[size_t(k)][1], 0.0);
            c.image.push_back(d.corners[size_t(k)]);
        }
        c.ids.push_back(d.id);
    }
    return c;
}

std::string ids_text(const std::vector<TagDetection>& tags) {
    std::string s;
    for (const auto& d : tags) s += (s.empty() ? "" : ", ") + std::to_string(d.id);
    return s.empty() ? "none" : s;
}

}  // namespace

cv::Point2d ArenaCalibration::floor_point(cv::Point2d px) const { return floor_projection(px, 0); }

cv::Point2d ArenaCalibration::floor_projection(cv::Point2d px, double h) const {
    return floor_projection_undistorted(undistort_one(intrinsics, px), h);
}

cv::Point2d ArenaCalibration::floor_projection_undistorted(cv::Point2d u, double h) const {
    // Ray through the pixel in world coordinates, intersected with z = h; its (x, y) is the
    // point straight below the LED.
    const cv::Matx33d& K = intrinsics.K;
    cv::Vec3d n((u.x - K(0, 2)) / K(0, 0), (u.y - K(1, 2)) / K(1, 1), 1);
    n[0] -= K(0, 1) / K(0, 0) * n[1];
    cv::Vec3d d = pose.R.t() * n;
    cv::Vec3d C = pose.centre();
    if (std::fabs(d[2]) < 1e-12) return {std::nan(""), std::nan("")};
    double s = (h - C[2]) / d[2];
    return {C[0] + s * d[0], C[1] + s * d[1]};
}

cv::Point2d ArenaCalibration::project(const cv::Vec3d& w) const {
    std::vector<cv::Point3d> obj{{w[0], w[1], w[2]}};
    std::vector<cv::Point2d> img;
    cv::projectPoints(obj, pose.rvec(), pose.t, cv::Mat(intrinsics.K), intrinsics.dist, img);
    return img[0];
}

Intrinsics estimate_intrinsics_from_tags(const std::vector<TagDetection>& tags, const ArenaSpec& arena, cv::Size size) {
    Intrinsics nominal = Intrinsics::nominal(size);
    Correspondences c = match(tags, arena);
    if (c.ids.size() < 3) return nominal;
    std::vector<std::vector<cv::Point3f>> obj(1);
    std::vector<std::vector<cv::Point2f>> img(1);
    for (size_t i = 0; i < c.world.size(); ++i) {
        obj[0].emplace_back(float(c.world[i].x), float(c.world[i].y), 0.f);
        img[0].emplace_back(float(c.image[i].x), float(c.image[i].y));
    }
    cv::Mat K = cv::Mat(nominal.K).clone(), dist = cv::Mat::zeros(1, 5, CV_64F);
    std::vector<cv::Mat> rv, tv;
    int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_PRINCIPAL_POINT | cv::CALIB_FIX_ASPECT_RATIO |
                cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
    double rms = 0;
    try {
        rms = cv::calibrateCamera(obj, img, size, K, dist, rv, tv, flags);
    } catch (const cv::Exception&) {
        return nominal;
    }
    double f = K.at<double>(0, 0);
    // A near fronto-parallel view leaves f unobservable; then the estimate wanders off.
    if (!(rms < 2.0) || !(f > 0.3 * size.width && f < 4.0 * size.width)) return nominal;
    Intrinsics out = nominal;
    out.K = cv::Matx33d(K);
    return out;
}

ArenaCalibration calibrate_arena(const std::vector<TagDetection>& tags, const ArenaSpec& arena, const Intrinsics& intr,
                                 int min_tags) {
    Correspondences c = match(tags, arena);
    if (int(c.ids.size()) < min_tags)
        throw std::runtime_error("arena calibration: need at least " + std::to_string(min_tags) +
                                 " tags of the arena file in view, detected ids: " + ids_text(tags));
    ArenaCalibration cal;
    cal.intrinsics = intr;
    cal.tag_ids = c.ids;
    // Floor homography from undistorted corners.
    std::vector<cv::Point2d> und;
    cv::undistortPoints(c.image, und, cv::Mat(intr.K), intr.dist, cv::noArray(), cv::Mat(intr.K),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-12));
    std::vector<cv::Point2d> floor2;
    for (const auto& w : c.world) floor2.emplace_back(w.x, w.y);
    cv::Mat H = cv::findHomography(floor2, und, 0);
    if (H.empty()) throw std::runtime_error("arena calibration: degenerate tag layout, no floor homography");
    cal.H_floor_to_px = cv::Matx33d(H);
    double hs = 0;
    for (size_t i = 0; i < floor2.size(); ++i) {
        cv::Vec3d p = cal.H_floor_to_px * cv::Vec3d(floor2[i].x, floor2[i].y, 1);
        double dx = p[0] / p[2] - und[i].x, dy = p[1] / p[2] - und[i].y;
        hs += dx * dx + dy * dy;
    }
    cal.homography_rms_px = std::sqrt(hs / floor2.size());
    // Camera pose: planar IPPE for the start, then Levenberg-Marquardt on all corners.
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(c.world, c.image, cv::Mat(intr.K), intr.dist, rvec, tvec, false, cv::SOLVEPNP_IPPE))
        throw std::runtime_error("arena calibration: camera pose estimation failed");
    cv::solvePnPRefineLM(c.world, c.image, cv::Mat(intr.K), intr.dist, rvec, tvec,
                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
    cal.pose = CameraPose::from_rvec_tvec(rvec, tvec);
    if (cal.pose.centre()[2] <= 0)
        throw std::runtime_error(
            "arena calibration: camera found below the floor; check tag positions in the arena file");
    std::vector<cv::Point2d> rep;
    cv::projectPoints(c.world, rvec, tvec, cv::Mat(intr.K), intr.dist, rep);
    double s = 0, mx = 0;
    for (size_t i = 0; i < rep.size(); ++i) {
        double e = cv::norm(rep[i] - c.image[i]);
        s += e * e;
        mx = std::max(mx, e);
    }
    cal.reprojection_rms_px = std::sqrt(s / rep.size());
    cal.reprojection_max_px = mx;
    return cal;
}

void save_arena_calibration(const std::string& path, const ArenaCalibration& cal) {
    cv::FileStorage fs;
    bool ok = false;
    try {
        ok = fs.open(path, cv::FileStorage::WRITE);
    } catch (const std::exception&) {
    }
    if (!ok) throw std::runtime_error("cannot write arena calibration file '" + path + "'");
    fs << "image_width" << cal.intrinsics.image_size.width << "image_height" << cal.intrinsics.image_size.height;
    fs << "camera_matrix" << cv::Mat(cal.intrinsics.K) << "distortion_coefficients" << cal.intrinsics.dist;
    fs << "rotation_vector" << cv::Mat(cal.pose.rvec()) << "translation_vector" << cv::Mat(cal.pose.t);
    fs << "camera_centre_mm" << cv::Mat(cal.pose.centre());
    fs << "floor_to_pixel_homography" << cv::Mat(cal.H_floor_to_px);
    fs << "tag_ids" << cal.tag_ids;
    fs << "reprojection_rms_px" << cal.reprojection_rms_px << "reprojection_max_px" << cal.reprojection_max_px;
}

ArenaCalibration load_arena_calibration(const std::string& path) {
    ArenaCalibration cal;
    cal.intrinsics = load_intrinsics(path);
    cv::FileStorage fs(path, cv::FileStorage::READ);
    cv::Mat r, t, H;
    fs["rotation_vector"] >> r;
    fs["translation_vector"] >> t;
    fs["floor_to_pixel_homography"] >> H;
    if (r.total() != 3) throw std::runtime_error(path + ": missing key 'rotation_vector'");
    if (t.total() != 3) throw std::runtime_error(path + ": missing key 'translation_vector'");
    if (H.rows != 3 || H.cols != 3) throw std::runtime_error(path + ": missing key 'floor_to_pixel_homography'");
    r.convertTo(r, CV_64F);
    t.convertTo(t, CV_64F);
    H.convertTo(H, CV_64F);
    cal.pose = CameraPose::from_rvec_tvec(cv::Vec3d(r.reshape(1, 3)), cv::Vec3d(t.reshape(1, 3)));
    cal.H_floor_to_px = cv::Matx33d(H);
    fs["tag_ids"] >> cal.tag_ids;
    fs["reprojection_rms_px"] >> cal.reprojection_rms_px;
    fs["reprojection_max_px"] >> cal.reprojection_max_px;
    return cal;
}

}  // namespace gl::vision
