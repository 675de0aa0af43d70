// Camera intrinsics from chessboard views (OpenCV's calibration sample procedure):
// findChessboardCorners + cornerSubPix on each view, views too similar to an accepted one are
// skipped, then calibrateCamera with the 5-coefficient distortion model.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "vision/camera_model.h"
#include "vision/camera_pose.h"

namespace gl::vision {

struct ChessboardSpec {
    cv::Size inner_corners{9, 6};
    double square_mm = 25;
};

class ChessboardCalibrator {
public:
    explicit ChessboardCalibrator(const ChessboardSpec& spec, double min_motion_px = 20);
    // Returns true if the view was accepted (board found and far enough from earlier views).
    bool add_view(const cv::Mat& frame);
    int views() const { return int(image_points_.size()); }
    // Throws std::runtime_error with fewer than 3 views.
    Intrinsics calibrate() const;

private:
    ChessboardSpec spec_;
    double min_motion_px_;
    cv::Size image_size_;
    std::vector<std::vector<cv::Point2f>> image_points_;
};

// A synthetic chessboard view (white margin of one square) through the given camera, for tests
// and `calibrate-camera --camera sim`. The board lies in its own z = 0 plane, origin at a corner.
cv::Mat render_chessboard(const Intrinsics& intr, const CameraPose& board_to_camera, const ChessboardSpec& spec,
                          double noise_sigma = 1.0, unsigned seed = 1);
// A set of varied board poses covering the image, as a careful human would hold the board.
std::vector<CameraPose> chessboard_demo_poses(const ChessboardSpec& spec, int n);

}  // namespace gl::vision
