// Arena calibration: from the AprilTags seen in a frame and the camera intrinsics, the floor
// homography (undistorted pixels <-> floor mm) and the camera pose; then the mapping from the
// LED's pixel to its floor projection, correcting the parallax of the LED's height.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vision/arena_spec.h"
#include "vision/camera_model.h"
#include "vision/camera_pose.h"
#include "vision/tag_detector.h"

namespace gl::vision {

struct ArenaCalibration {
    Intrinsics intrinsics;
    CameraPose pose;
    cv::Matx33d H_floor_to_px = cv::Matx33d::eye();  // floor (x, y, 1) -> undistorted pixels
    std::vector<int> tag_ids;                        // tags used
    double reprojection_rms_px = 0;                  // of the tag corners through the pose
    double reprojection_max_px = 0;
    double homography_rms_px = 0;

    // Floor point seen at distorted pixel `px` (no height correction: a point on the floor).
    cv::Point2d floor_point(cv::Point2d px) const;
    // Floor projection of a point at `height_mm` above the floor imaged at `px`: intersects the
    // pixel's ray with the plane z = height, i.e. corrects the parallax.
    cv::Point2d floor_projection(cv::Point2d px, double height_mm) const;
    // Same, from an already undistorted pixel.
    cv::Point2d floor_projection_undistorted(cv::Point2d upx, double height_mm) const;
    // Distorted pixel where a world point is imaged.
    cv::Point2d project(const cv::Vec3d& world_mm) const;
};

// Throws std::runtime_error if fewer than `min_tags` known tags are detected (naming those seen).
ArenaCalibration calibrate_arena(const std::vector<TagDetection>& tags, const ArenaSpec& arena,
                                 const Intrinsics& intrinsics, int min_tags = 2);

// Without an intrinsics file: estimates the focal length from the tags (principal point at the
// centre, no distortion); falls back to a 60 degree field of view when the view is too
// fronto-parallel for the focal length to be observable.
Intrinsics estimate_intrinsics_from_tags(const std::vector<TagDetection>& tags, const ArenaSpec& arena,
                                         cv::Size image_size);

// FileStorage YAML of the result (intrinsics keys as in camera_model.h plus the pose).
void save_arena_calibration(const std::string& path, const ArenaCalibration& cal);
ArenaCalibration load_arena_calibration(const std::string& path);

}  // namespace gl::vision
