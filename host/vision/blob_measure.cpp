#include "vision/blob_measure.h"

#include <algorithm>
#include <cmath>

namespace gl::vision {

namespace {

BlobMeasurement measure_once(const cv::Mat& g, cv::Point c, int hw, const cv::Mat* bg, const cv::Mat* bgv) {
    BlobMeasurement m;
    if (c.x - hw < 0 || c.y - hw < 0 || c.x + hw >= g.cols || c.y + hw >= g.rows) return m;
    cv::Rect win(c.x - hw, c.y - hw, 2 * hw + 1, 2 * hw + 1);
    cv::Mat sub;  // the window as float, background removed when the model covers it
    g(win).convertTo(sub, CV_32F);
    if (bg && bgv && !bg->empty() && bg->size() == g.size() && cv::countNonZero((*bgv)(win)) == win.area())
        sub -= (*bg)(win);
    auto px = [&](int dx, int dy) { return double(sub.at<float>(dy + hw, dx + hw)); };
    // Plane a + b*dx + c*dy through the border pixels (the border is symmetric, so the least
    // squares solution separates into three sums).
    double s = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    int n = 0;
    auto border = [&](int dx, int dy) {
        double v = px(dx, dy);
        s += v;
        sx += v * dx;
        sy += v * dy;
        sxx += double(dx) * dx;
        syy += double(dy) * dy;
        ++n;
    };
    for (int d = -hw; d <= hw; ++d) {
        border(d, -hw);
        border(d, hw);
    }
    for (int d = -hw + 1; d <= hw - 1; ++d) {
        border(-hw, d);
        border(hw, d);
    }
    const double a = s / n, bx = sx / sxx, by = sy / syy;
    double flux = 0, mx = 0, my = 0, peak = -1e9;
    for (int dy = -hw; dy <= hw; ++dy) {
        for (int dx = -hw; dx <= hw; ++dx) {
            double r = px(dx, dy) - (a + bx * dx + by * dy);
            flux += r;
            mx += r * dx;
            my += r * dy;
            peak = std::max(peak, r);
        }
    }
    if (!(flux > 0) || !(peak > 0)) return m;
    // The border's residual spread is the noise: the extent counts pixels clear of it.
    double b2 = 0;
    for (int d = -hw; d <= hw; ++d)
        for (int e : {-hw, hw}) {
            const double r1 = px(d, e) - (a + bx * d + by * e), r2 = px(e, d) - (a + bx * e + by * d);
            b2 += r1 * r1 + r2 * r2;
        }
    const double tenth_level = std::max(0.1 * peak, 3 * std::sqrt(b2 / (8.0 * hw + 4)));
    int area = 0, tenth = 0;
    double edge = 0;
    for (int dy = -hw; dy <= hw; ++dy) {
        for (int dx = -hw; dx <= hw; ++dx) {
            double r = px(dx, dy) - (a + bx * dx + by * dy);
            if (r > 0.5 * peak) ++area;
            if (r > tenth_level) ++tenth;
            if (std::abs(dx) == hw || std::abs(dy) == hw) edge = std::max(edge, std::fabs(r));
        }
    }
    m.ok = true;
    m.centre = {c.x + mx / flux, c.y + my / flux};
    m.contrast = peak;
    m.flux = flux;
    m.area_half_max = area;
    m.area_tenth = tenth;
    m.edge_fraction = edge / peak;
    m.half_window = hw;
    m.saturated = cv::countNonZero(g(win) == 255);
    return m;
}

}  // namespace

BlobMeasurement measure_blob(const cv::Mat& g, cv::Point2d seed, int hw, int iterations, const cv::Mat* bg,
                             const cv::Mat* bgv) {
    cv::Point c(int(std::lround(seed.x)), int(std::lround(seed.y)));
    BlobMeasurement m;
    for (int it = 0; it < std::max(1, iterations); ++it) {
        m = measure_once(g, c, hw, bg, bgv);
        if (!m.ok) return m;
        cv::Point next(int(std::lround(m.centre.x)), int(std::lround(m.centre.y)));
        if (next == c) break;
        c = next;
    }
    return m;
}

BlobMeasurement measure_blob_adaptive(const cv::Mat& g, cv::Point2d seed, int hw, int max_hw, double max_edge,
                                      const cv::Mat* bg, const cv::Mat* bgv) {
    BlobMeasurement m = measure_blob(g, seed, hw, 3, bg, bgv);
    // Grown while the spot overflows the window or its extent (a tenth of its peak, as a disc)
    // leaves less than a sixth of the window outside it.
    auto cramped = [&] { return 1.2 * std::sqrt(std::max(1, m.area_tenth) / CV_PI) + 1 > hw; };
    // A window inside a flat saturated core sees no signal: grown too.
    while ((!m.ok || m.edge_fraction > max_edge || cramped()) && hw < max_hw) {
        hw = std::min(max_hw, int(std::ceil(hw * 1.5)));
        m = measure_blob(g, m.ok ? m.centre : seed, hw, 3, bg, bgv);
    }
    return m;
}

std::vector<cv::Point> find_spot_candidates(const cv::Mat& g, cv::Rect roi, double min_contrast, int ring, int step,
                                            size_t max, const cv::Mat* allowed) {
    if (allowed && (allowed->empty() || allowed->size() != g.size())) allowed = nullptr;
    roi &= cv::Rect(ring, ring, g.cols - 2 * ring, g.rows - 2 * ring);
    std::vector<std::pair<int, cv::Point>> found;
    if (roi.width <= 0 || roi.height <= 0) return {};
    const int mc = int(std::ceil(min_contrast));
    const size_t st = g.step[0];
    for (int y = roi.y; y < roi.y + roi.height; y += step) {
        const uint8_t* row = g.ptr<uint8_t>(y);
        for (int x = roi.x; x < roi.x + roi.width; x += step) {
            const int v = row[x] - mc;
            if (v < row[x - ring] || v < row[x + ring]) continue;
            const uint8_t* p = row + x;
            if (v < *(p - ring * st) || v < *(p + ring * st)) continue;
            // Climb to the local maximum (the sparse scan may land on the spot's shoulder).
            cv::Point q(x, y);
            for (int k = 0; k < 2 * step + 2; ++k) {
                cv::Point best = q;
                int bv = g.at<uint8_t>(q);
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        cv::Point r(q.x + dx, q.y + dy);
                        if (r.x < 0 || r.y < 0 || r.x >= g.cols || r.y >= g.rows) continue;
                        if (g.at<uint8_t>(r) > bv) {
                            bv = g.at<uint8_t>(r);
                            best = r;
                        }
                    }
                if (best == q) break;
                q = best;
            }
            if (allowed && !allowed->at<uint8_t>(q)) continue;
            bool dup = false;
            for (auto& f : found)
                if (std::abs(f.second.x - q.x) <= 2 && std::abs(f.second.y - q.y) <= 2) dup = true;
            if (!dup) found.emplace_back(g.at<uint8_t>(q), q);
        }
    }
    std::sort(found.begin(), found.end(), [](auto& a, auto& b) { return a.first > b.first; });
    std::vector<cv::Point> out;
    for (size_t i = 0; i < found.size() && i < max; ++i) out.push_back(found[i].second);
    return out;
}

}  // namespace gl::vision
