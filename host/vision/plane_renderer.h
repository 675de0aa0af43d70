// Renders what a distorted pinhole camera sees of a textured floor plane (z = 0): each pixel is
// traced back to the floor through the exact inverse of the lens model and shaded by a caller
// function; pixels whose footprint crosses an edge are supersampled so edges are anti-aliased
// at sub-pixel accuracy (the AprilTag corner fit depends on it).
#pragma once
#include <functional>
#include <opencv2/core.hpp>

#include "vision/camera_model.h"
#include "vision/camera_pose.h"

namespace gl::vision {

using FloorShader = std::function<float(double x_mm, double y_mm)>;

// Returns a CV_32F image of intrinsics.image_size. Pixels whose ray misses the floor get `sky`.
cv::Mat render_floor(const Intrinsics& intr, const CameraPose& pose, const FloorShader& shade, int supersample = 6,
                     float sky = 0);

}  // namespace gl::vision
