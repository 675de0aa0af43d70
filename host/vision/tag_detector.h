// AprilTag (tag36h11) detection with Debian's libapriltag 3.3, run directly on a cv::Mat's
// buffer (the .so exports no image_u8 helpers, so the Mat is wrapped in an image_u8_t).
#pragma once
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace gl::vision {

struct TagDetection {
    int id = -1;
    int hamming = 0;
    double decision_margin = 0;
    cv::Point2d centre;
    // libapriltag's order: tag coordinates (-1,1), (1,1), (1,-1), (-1,-1), in distorted pixels
    // with OpenCV's convention (pixel centres at integer coordinates).
    std::array<cv::Point2d, 4> corners;
};

struct TagDetectorConfig {
    float quad_decimate = 1.0f;  // 1 keeps full-resolution quads (small tags at 1 m)
    float quad_sigma = 0.0f;
    int threads = 1;
    bool refine_edges = true;
    int max_hamming = 1;
};

class TagDetector {
public:
    explicit TagDetector(const TagDetectorConfig& cfg = {});
    ~TagDetector();
    TagDetector(const TagDetector&) = delete;
    TagDetector& operator=(const TagDetector&) = delete;
    // `grey` must be CV_8UC1 (a colour frame is converted first). Sorted by id.
    std::vector<TagDetection> detect(const cv::Mat& grey);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gl::vision
