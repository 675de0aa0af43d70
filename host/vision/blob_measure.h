// Measuring one bright spot: background-subtracted, intensity-weighted centroid in a small
// window, with the figures the LED tracker gates on (contrast, size, whether it overflows the
// window), and finding candidate spots in a region.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace gl::vision {

struct BlobMeasurement {
    bool ok = false;           // the window was inside the image and had signal
    cv::Point2d centre;        // sub-pixel centroid (pixel centres at integer coordinates)
    double contrast = 0;       // peak above the local background (grey levels)
    double flux = 0;           // summed signal above the background
    int area_half_max = 0;     // pixels brighter than half the contrast
    int area_tenth = 0;        // pixels brighter than a tenth of the contrast and 3 x the noise
                               // (the spot's extent)
    int saturated = 0;         // pixels at the sensor's maximum (255): a clipped core
    int half_window = 0;       // the window the spot was measured in
    double edge_fraction = 0;  // largest residual on the window border / contrast (a blob that
                               // overflows the window, e.g. a broad reflection, is large)
};

// The background is the plane fitted to the window's border pixels (it follows uneven
// lighting); the centroid is recomputed around the previous estimate `iterations` times so the
// window ends centred on the spot, where a background error biases it least.
// With `background` (CV_32F, the scene without the LED) valid over the whole window, the frame
// minus the background is measured instead, so edges of the scene (the fabric's border, a tag)
// next to the spot do not bias the centroid; the border plane then only absorbs lighting drift.
BlobMeasurement measure_blob(const cv::Mat& grey, cv::Point2d seed, int half_window, int iterations = 3,
                             const cv::Mat* background = nullptr, const cv::Mat* background_valid = nullptr);

// As measure_blob, growing the window from `half_window` (x 1.5 a step, up to max_half_window)
// while the spot overflows it (edge_fraction above max_edge_fraction) or its extent comes near
// the border: spots of any size.
BlobMeasurement measure_blob_adaptive(const cv::Mat& grey, cv::Point2d seed, int half_window, int max_half_window,
                                      double max_edge_fraction, const cv::Mat* background = nullptr,
                                      const cv::Mat* background_valid = nullptr);

// Local maxima in `roi` at least `min_contrast` above the pixels `ring` px away on all four
// sides, scanned every `step` pixels then climbed to the maximum; strongest first, at most `max`.
// With `allowed` (CV_8UC1, frame size), only maxima where it is non-zero.
std::vector<cv::Point> find_spot_candidates(const cv::Mat& grey, cv::Rect roi, double min_contrast, int ring, int step,
                                            size_t max, const cv::Mat* allowed = nullptr);

}  // namespace gl::vision
