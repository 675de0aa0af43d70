#include "vision/tag_detector.h"

#include <algorithm>
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace gl::vision {

struct TagDetector::Impl {
    apriltag_family_t* family = nullptr;
    apriltag_detector_t* det = nullptr;
    TagDetectorConfig cfg;
};

TagDetector::TagDetector(const TagDetectorConfig& cfg) : impl_(std::make_unique<Impl>()) {
    impl_->cfg = cfg;
    impl_->family = tag36h11_create();
    impl_->det = apriltag_detector_create();
    if (!impl_->family || !impl_->det) throw std::runtime_error("libapriltag: cannot create the tag36h11 detector");
    apriltag_detector_add_family_bits(impl_->det, impl_->family, cfg.max_hamming);
    impl_->det->quad_decimate = cfg.quad_decimate;
    impl_->det->quad_sigma = cfg.quad_sigma;
    impl_->det->nthreads = cfg.threads;
    impl_->det->refine_edges = cfg.refine_edges;
}

TagDetector::~TagDetector() {
    if (impl_->det) apriltag_detector_destroy(impl_->det);
    if (impl_->family) tag36h11_destroy(impl_->family);
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& frame) {
    cv::Mat grey;
    if (frame.type() == CV_8UC1) grey = frame.isContinuous() ? frame : frame.clone();
    else if (frame.type() == CV_8UC3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    else throw std::invalid_argument("TagDetector::detect: expected an 8-bit grey or BGR image");
    image_u8_t im{grey.cols, grey.rows, int(grey.step[0]), grey.data};
    zarray_t* found = apriltag_detector_detect(impl_->det, &im);
    std::vector<TagDetection> out;
    for (int i = 0; i < zarray_size(found); ++i) {
        apriltag_detection_t* d = nullptr;
        zarray_get(found, i, &d);
        TagDetection t;
        t.id = d->id;
        t.hamming = d->hamming;
        t.decision_margin = d->decision_margin;
        // libapriltag puts pixel centres at +0.5 (a pixel spans [i, i+1)); OpenCV, the LED tracker
        // and the camera model put them at integers. Measured on the virtual camera: without this
        // shift every corner is off by (+0.5, +0.5) px, i.e. ~0.6 mm on the floor at 1 m.
        t.centre = {d->c[0] - 0.5, d->c[1] - 0.5};
        for (int k = 0; k < 4; ++k) t.corners[size_t(k)] = {d->p[k][0] - 0.5, d->p[k][1] - 0.5};
        out.push_back(t);
    }
    apriltag_detections_destroy(found);
    std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
    return out;
}

}  // namespace gl::vision
