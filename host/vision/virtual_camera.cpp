#include "vision/virtual_camera.h"

#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <opencv2/calib3d.hpp>
#include <thread>

#include "vision/plane_renderer.h"
#include "vision/tag_render.h"

namespace gl::vision {

Intrinsics VirtualCameraConfig::default_intrinsics() {
    Intrinsics in;
    in.image_size = {640, 480};
    in.K = cv::Matx33d(800, 0, 322.5, 0, 801, 237.0, 0, 0, 1);
    in.dist = (cv::Mat_<double>(1, 5) << -0.12, 0.03, 0.0006, -0.0004, 0.0);
    return in;
}

CameraPose VirtualCameraConfig::pose() const {
    return CameraPose::looking_down({look_at_mm[0], look_at_mm[1], 0}, distance_mm, tilt_deg, roll_deg);
}

LedLook led_look(double sigma_px, double peak, double bloom_fraction, double exposure_s) {
    LedLook l;
    l.sigma_px = sigma_px;
    l.peak = peak;
    l.bloom_fraction = bloom_fraction;
    l.exposure_s = exposure_s;
    return l;
}

LedLook random_led_look(unsigned seed, int width) {
    std::mt19937 rng(seed * 2654435761u + 0x1ed);
    std::uniform_real_distribution<double> u(0, 1);
    LedLook l;
    l.sigma_px = (1.0 + 2.0 * u(rng)) * width / 640.0;
    l.peak = 80 * std::pow(600.0 / 80, u(rng));  // log-uniform: as many dim as saturated
    l.bloom_fraction = u(rng) < 0.5 ? 0 : 0.05 + 0.1 * u(rng);
    l.exposure_s = 0.010 * u(rng);
    return l;
}

LedLook VirtualCameraConfig::led_look() const {
    return {led_sigma_px, led_peak, led_bloom_fraction, led_bloom_sigma_px, exposure_s};
}

void VirtualCameraConfig::set_led_look(const LedLook& l) {
    led_sigma_px = l.sigma_px;
    led_peak = l.peak;
    led_bloom_fraction = l.bloom_fraction;
    led_bloom_sigma_px = l.bloom_sigma_px;
    exposure_s = l.exposure_s;
}

namespace {

struct TagShade {
    double x0, y_top, cell;  // left edge and top edge (max y) of the 10-cell grid
    TagCells cells;
};

// One frame's random part (VirtualCamera::FrameRandom): the dropout draw, then the noise seed
// for cv::randn (or, with a noise pool, the offset into it), from rng; base = the 8-bit
// background with that noise.
void draw_frame_random(std::mt19937& rng, const cv::Mat& background, const cv::Mat& pool, double noise_sigma,
                       double dropout_probability, VirtualCamera::FrameRandom& r) {
    std::uniform_real_distribution<double> uni(0, 1);
    r.dropped = dropout_probability > 0 && uni(rng) < dropout_probability;
    if (noise_sigma > 0) {
        if (!pool.empty()) {
            const size_t span = pool.total() - background.total();
            const size_t offset = size_t(rng()) % (span + 1);
            r.noise = cv::Mat(background.size(), CV_32F, const_cast<float*>(pool.ptr<float>()) + offset);
        } else {
            r.noise.create(background.size(), CV_32F);
            cv::theRNG().state = uint64_t(rng()) | 1;
            cv::randn(r.noise, 0, noise_sigma);
            r.cv_rng_state = cv::theRNG().state;
        }
        cv::Mat sum;
        cv::add(background, r.noise, sum);
        sum.convertTo(r.base, CV_8U);  // rounds and saturates like a sensor
    } else {
        background.convertTo(r.base, CV_8U);
    }
}

}  // namespace

// The noise_ahead worker: draws the next frame's random part while the caller works, one frame
// ahead, from its own copy of the camera's generator (the camera no longer draws). The worker
// writes next_ only while ready_ is false; take() swaps it out only while ready_ is true; both
// under m_.
class VirtualCamera::Ahead {
public:
    Ahead(const std::mt19937& rng, const cv::Mat& background, const cv::Mat& pool, double noise_sigma,
          double dropout_probability)
        : rng_(rng), background_(background), pool_(pool), noise_sigma_(noise_sigma), dropout_(dropout_probability) {
        thread_ = std::thread([this] { run(); });
    }
    ~Ahead() {
        {
            std::lock_guard l(m_);
            stop_ = true;
        }
        cv_.notify_all();
        thread_.join();
    }
    Ahead(const Ahead&) = delete;
    Ahead& operator=(const Ahead&) = delete;

    // The next frame's random part (waits for the worker), and the worker starts on the one after.
    void take(FrameRandom& out) {
        std::unique_lock l(m_);
        cv_.wait(l, [&] { return ready_ || error_; });
        if (error_) std::rethrow_exception(error_);
        std::swap(out, next_);
        ready_ = false;
        l.unlock();
        cv_.notify_all();
    }

private:
    void run() {
        try {
            for (;;) {
                {
                    std::unique_lock l(m_);
                    cv_.wait(l, [&] { return !ready_ || stop_; });
                    if (stop_) return;
                }
                draw_frame_random(rng_, background_, pool_, noise_sigma_, dropout_, next_);
                {
                    std::lock_guard l(m_);
                    ready_ = true;
                }
                cv_.notify_all();
            }
        } catch (...) {
            std::lock_guard l(m_);
            error_ = std::current_exception();
            cv_.notify_all();
        }
    }

    std::mt19937 rng_;
    const cv::Mat background_, pool_;
    const double noise_sigma_, dropout_;
    FrameRandom next_;
    std::mutex m_;
    std::condition_variable cv_;
    bool ready_ = false, stop_ = false;
    std::exception_ptr error_;
    std::thread thread_;
};

VirtualCamera::VirtualCamera(const ArenaSpec& arena, const VirtualCameraConfig& cfg)
    : arena_(arena), cfg_(cfg), pose_(cfg.pose()), rng_(cfg.seed) {
    std::vector<TagShade> tags;
    for (const auto& t : arena.tags) {
        double cell = t.size_mm / 8;  // the black square is 8 cells; the white border adds one each side
        tags.push_back({t.x_mm - 5 * cell, t.y_mm + 5 * cell, cell, tag36h11_cells(t.id)});
    }
    const double L = arena.length_mm, Wd = arena.width_mm;
    const float fg = cfg.floor_grey, bl = cfg.tag_black, wh = cfg.tag_white, out = cfg.outside_grey;
    FloorShader shade = [=](double x, double y) -> float {
        for (const auto& t : tags) {
            double u = (x - t.x0) / t.cell, v = (t.y_top - y) / t.cell;  // v: rows down the printed tag
            if (u >= 0 && u < 10 && v >= 0 && v < 10) return t.cells[int(v)][int(u)] ? wh : bl;
        }
        if (x < 0 || y < 0 || x > L || y > Wd) return out;
        // Uneven lighting: brighter towards one corner, so no single global threshold is right.
        return fg + float(15.0 * (x / L) + 8.0 * (y / Wd));
    };
    background_ = render_floor(cfg.intrinsics, pose_, shade, 6, cfg.outside_grey * 0.5f);
    work_ = background_.clone();
    if (cfg.noise_pool_frames < 0) throw std::invalid_argument("VirtualCameraConfig.noise_pool_frames must be >= 0");
    if (cfg.noise_pool_frames > 0 && cfg.noise_sigma > 0) {
        noise_pool_.create(1, int(background_.total()) * (cfg.noise_pool_frames + 1), CV_32F);
        cv::theRNG().state = uint64_t(rng_()) | 1;
        cv::randn(noise_pool_, 0, cfg.noise_sigma);
    }
    if (cfg.noise_ahead)
        ahead_ = std::make_unique<Ahead>(rng_, background_, noise_pool_, cfg.noise_sigma, cfg.dropout_probability);
}

VirtualCamera::~VirtualCamera() = default;
VirtualCamera::VirtualCamera(VirtualCamera&&) = default;
VirtualCamera& VirtualCamera::operator=(VirtualCamera&&) = default;

cv::Point2d VirtualCamera::project(const cv::Vec3d& w) const {
    std::vector<cv::Point3d> obj{{w[0], w[1], w[2]}};
    std::vector<cv::Point2d> img;
    cv::projectPoints(obj, pose_.rvec(), pose_.t, cv::Mat(cfg_.intrinsics.K), cfg_.intrinsics.dist, img);
    return img[0];
}

void VirtualCamera::add_spot(cv::Point2d c, double sigma, double peak) {
    // Pixel-integrated Gaussian (difference of erf per axis): the exact image of a blurred point,
    // so its intensity centroid is unbiased.
    cv::Mat& img = work_;
    const int r = int(std::ceil(5 * sigma)) + 1;
    const int i0 = std::max(0, int(std::floor(c.x)) - r), i1 = std::min(img.cols - 1, int(std::floor(c.x)) + r);
    const int j0 = std::max(0, int(std::floor(c.y)) - r), j1 = std::min(img.rows - 1, int(std::floor(c.y)) + r);
    if (i0 > i1 || j0 > j1) return;
    const cv::Rect box(i0, j0, i1 - i0 + 1, j1 - j0 + 1);
    // Overlapping boxes (the sub-spots of a streak) merge into their bounding box.
    if (!dirty_.empty() && (dirty_.back() & box).area() > 0) dirty_.back() |= box;
    else dirty_.push_back(box);
    const double k = 1.0 / (std::sqrt(2.0) * sigma);
    const double total = peak * 2 * CV_PI * sigma * sigma;
    std::vector<double> ex(size_t(i1 - i0 + 1)), ey(size_t(j1 - j0 + 1));
    for (int i = i0; i <= i1; ++i)
        ex[size_t(i - i0)] = 0.5 * (std::erf((i + 0.5 - c.x) * k) - std::erf((i - 0.5 - c.x) * k));
    for (int j = j0; j <= j1; ++j)
        ey[size_t(j - j0)] = 0.5 * (std::erf((j + 0.5 - c.y) * k) - std::erf((j - 0.5 - c.y) * k));
    for (int j = j0; j <= j1; ++j) {
        float* row = img.ptr<float>(j);
        for (int i = i0; i <= i1; ++i) row[i] += float(total * ex[size_t(i - i0)] * ey[size_t(j - j0)]);
    }
}

void VirtualCamera::add_led(cv::Point2d a, cv::Point2d b) {
    const double len = cv::norm(b - a);
    // Sub-spots a quarter pixel apart along the streak sum to a uniform line blurred by sigma.
    const int n = std::max(1, int(std::ceil(len / 0.25)));
    for (int i = 0; i < n; ++i) {
        const double f = n == 1 ? 0.5 : double(i) / (n - 1);
        add_spot(a + (b - a) * f, cfg_.led_sigma_px, cfg_.led_peak / n);
    }
    if (cfg_.led_bloom_fraction > 0) {
        const double bs = cfg_.led_bloom_sigma_px > 0 ? cfg_.led_bloom_sigma_px : 4 * cfg_.led_sigma_px;
        add_spot((a + b) * 0.5, bs, cfg_.led_bloom_fraction * cfg_.led_peak);
    }
}

cv::Mat VirtualCamera::render(double x, double y, double t_s, RenderTruth* truth) {
    if (ahead_) ahead_->take(random_);
    else draw_frame_random(rng_, background_, noise_pool_, cfg_.noise_sigma, cfg_.dropout_probability, random_);
    const double h = arena_.led_height_mm;
    cv::Point2d led = project({x, y, h});
    bool dropped = random_.dropped;
    for (const auto& w : cfg_.led_hidden_s)
        if (t_s >= w.first && t_s < w.second) dropped = true;
    bool inside = led.x >= 0 && led.y >= 0 && led.x <= work_.cols - 1 && led.y <= work_.rows - 1;
    // The LED's velocity from the previous frame (a frame more than 0.25 s ago: standing).
    const double dt = t_s - last_t_;
    const double vx = dt > 0 && dt < 0.25 ? (x - last_x_) / dt : 0, vy = dt > 0 && dt < 0.25 ? (y - last_y_) / dt : 0;
    last_x_ = x;
    last_y_ = y;
    last_t_ = t_s;
    if (!dropped) {
        const double e = 0.5 * cfg_.exposure_s;
        if (e > 0 && (vx != 0 || vy != 0))
            add_led(project({x - vx * e, y - vy * e, h}), project({x + vx * e, y + vy * e, h}));
        else add_led(led, led);
    }
    for (const auto& s : cfg_.extra_spots) {
        if (t_s < s.t_on_s || t_s >= s.t_off_s) continue;
        cv::Vec3d p = s.follows_led ? cv::Vec3d(x + s.x_mm, y + s.y_mm, s.z_mm)
                                    : cv::Vec3d(s.x_mm + s.vx_mm_s * t_s, s.y_mm + s.vy_mm_s * t_s, s.z_mm);
        if (s.follows_led && dropped) continue;  // a reflection vanishes with its source
        add_spot(project(p), s.sigma_px, s.peak);
    }
    // The frame is the background with the noise (random_.base) except where spots were drawn:
    // there (background + spots) + noise, rounded and saturated like a sensor. Then work_ is the
    // background again.
    cv::Mat out = random_.base.clone();
    for (const cv::Rect& box : dirty_) {
        cv::Mat dst = out(box);
        if (cfg_.noise_sigma > 0) {
            cv::Mat sum;
            cv::add(work_(box), random_.noise(box), sum);
            sum.convertTo(dst, CV_8U);
        } else {
            work_(box).convertTo(dst, CV_8U);
        }
    }
    for (const cv::Rect& box : dirty_) background_(box).copyTo(work_(box));
    dirty_.clear();
    if (cfg_.noise_sigma > 0 && noise_pool_.empty())
        cv::theRNG().state = random_.cv_rng_state;  // as if drawn on this thread
    if (truth) {
        truth->t_s = t_s;
        truth->led_x_mm = x;
        truth->led_y_mm = y;
        truth->led_px = led;
        truth->led_visible = inside && !dropped;
    }
    return out;
}

}  // namespace gl::vision
