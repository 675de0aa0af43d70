#include "trainer/path_length.h"
#include <algorithm>
#include <cmath>

namespace gl::trainer {
namespace {

double dist(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Centred window of half-width `half`, shrunk symmetrically near the ends.
template <typename Reduce>
std::vector<Point2> centred_filter(const std::vector<Point2>& in, int window, Reduce reduce) {
    const int n = static_cast<int>(in.size());
    const int half = window / 2;
    std::vector<Point2> out(in.size());
    std::vector<double> xs, ys;
    for (int i = 0; i < n; ++i) {
        const int h = std::min({half, i, n - 1 - i});
        xs.clear();
        ys.clear();
        for (int j = i - h; j <= i + h; ++j) {
            xs.push_back(in[static_cast<std::size_t>(j)].x);
            ys.push_back(in[static_cast<std::size_t>(j)].y);
        }
        out[static_cast<std::size_t>(i)] = {reduce(xs), reduce(ys)};
    }
    return out;
}

double median(std::vector<double>& v) {
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;  // windows are odd-sized, so this is the exact median
}

double mean(std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
}

}  // namespace

std::vector<Point2> smooth_path(const std::vector<Point2>& raw, const PathSmoothing& p) {
    std::vector<Point2> m = p.median_window > 1 ? centred_filter(raw, p.median_window, median) : raw;
    return p.smooth_window > 1 ? centred_filter(m, p.smooth_window, mean) : m;
}

double resampled_length(const std::vector<Point2>& pts, double step_mm) {
    if (pts.size() < 2) return 0;
    double length = 0;
    Point2 anchor = pts.front();
    for (std::size_t i = 1; i < pts.size(); ++i) {
        double d = dist(pts[i], anchor);
        if (d >= step_mm) {
            length += d;
            anchor = pts[i];
        }
    }
    return length + dist(pts.back(), anchor);
}

double raw_length(const std::vector<Point2>& pts) {
    double length = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) length += dist(pts[i], pts[i - 1]);
    return length;
}

}  // namespace gl::trainer
