#include "vision/frame_source.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace gl::vision {

namespace fs = std::filesystem;

LedPath demo_led_path(const ArenaSpec& a, double period) {
    const double cx = a.length_mm / 2, cy = a.width_mm / 2;
    const double ax = a.length_mm * 0.42, ay = a.width_mm * 0.40;
    return [=](double t) {
        double w = 2 * CV_PI * t / period;
        return cv::Point2d(cx + ax * std::sin(w), cy + ay * std::sin(2 * w));
    };
}

SimFrameSource::SimFrameSource(const ArenaSpec& arena, const SimSettings& s)
    : s_(s), cam_(arena, s.camera), rng_(s.camera.seed + 7) {
    if (!s_.path) s_.path = demo_led_path(arena);
    if (!(s_.fps > 0)) throw std::invalid_argument("sim: fps must be > 0");
}

bool SimFrameSource::read(Frame& out) {
    std::uniform_real_distribution<double> uni(0, 1);
    std::normal_distribution<double> jit(0, s_.jitter_s);
    for (;;) {
        double t_nom = double(k_) / s_.fps;
        if (t_nom > s_.duration_s) return false;
        int64_t k = k_++;
        if (s_.frame_drop_probability > 0 && uni(rng_) < s_.frame_drop_probability) continue;
        // The exposure happens at a jittered instant; the frame is stamped with it.
        double t = std::max(0.0, t_nom + (s_.jitter_s > 0 ? jit(rng_) : 0.0));
        cv::Point2d p = s_.path(t);
        out.image = cam_.render(p.x, p.y, t, &out.truth);
        out.t_s = t;
        out.index = k;
        return true;
    }
}

namespace {

class CaptureSource : public FrameSource {
public:
    CaptureSource(std::string name, bool live, double fps) : name_(std::move(name)), live_(live), fps_(fps) {}
    cv::VideoCapture cap;
    bool read(Frame& out) override {
        if (!cap.grab()) return false;
        double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
        if (!cap.retrieve(out.image) || out.image.empty()) return false;
        if (live_) {
            out.t_s = now;  // stamped at grab: the driver hands over the newest buffer
            out.index = k_++;
            // A gap of more than 1.5 nominal periods: the driver or camera dropped frames.
            if (k_ > 1 && fps_ > 0) {
                int64_t missing = int64_t(std::floor((now - last_t_) * fps_ + 0.5)) - 1;
                if (missing > 0) {
                    out.index += missing;
                    k_ += missing;
                }
            }
            last_t_ = now;
        } else {
            out.index = k_++;
            out.t_s = double(out.index) / fps_;
        }
        return true;
    }
    std::string name() const override { return name_; }
    bool is_live() const override { return live_; }
    double nominal_fps() const override { return fps_; }
    double now_s() const override {
        return live_ ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() : NAN;
    }
    void set_fps(double f) { fps_ = f; }
    void start_clock() { t0_ = std::chrono::steady_clock::now(); }

private:
    std::string name_;
    bool live_;
    double fps_;
    int64_t k_ = 0;
    double last_t_ = 0;
    std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

class ImageSequenceSource : public FrameSource {
public:
    ImageSequenceSource(std::string pattern, double fps) : pattern_(std::move(pattern)), fps_(fps) {
        parse_pattern();
        for (int start : {0, 1}) {
            if (fs::exists(path(start))) {
                k_ = start;
                first_ = start;
                return;
            }
        }
        throw std::runtime_error("image sequence '" + pattern_ + "': no first frame (" + path(0) + " or " + path(1) +
                                 ") exists");
    }
    bool read(Frame& out) override {
        std::string p = path(k_);
        if (!fs::exists(p)) return false;
        out.image = cv::imread(p, cv::IMREAD_UNCHANGED);
        if (out.image.empty()) throw std::runtime_error("image sequence: cannot decode '" + p + "'");
        if (out.image.channels() == 4) out.image = out.image.reshape(1, 0);  // never expected; keep type simple
        out.index = k_ - first_;
        out.t_s = double(out.index) / fps_;
        ++k_;
        return true;
    }
    std::string name() const override { return pattern_; }
    double nominal_fps() const override { return fps_; }

private:
    // The pattern holds one frame number, %d or %0Nd (zero-padded to N digits, as ffmpeg and
    // OpenCV read it), and %% for a literal '%'; any other conversion is refused.
    void parse_pattern() {
        bool found = false;
        for (size_t i = 0; i < pattern_.size(); ++i) {
            std::string& out = found ? suffix_ : prefix_;
            if (pattern_[i] != '%') {
                out += pattern_[i];
                continue;
            }
            if (pattern_.compare(i, 2, "%%") == 0) {
                out += '%';
                ++i;
                continue;
            }
            size_t end = i + 1;  // at the 'd'
            int width = 0;
            if (end < pattern_.size() && pattern_[end] == '0') {
                ++end;
                while (end < pattern_.size() && end - i <= 3 && std::isdigit(static_cast<unsigned char>(pattern_[end])))
                    width = width * 10 + (pattern_[end++] - '0');
                if (width == 0) end = pattern_.size();  // "%0" with no width: refused below
            }
            if (found || end >= pattern_.size() || pattern_[end] != 'd')
                throw std::runtime_error("image sequence '" + pattern_ + "': bad conversion at offset " +
                                         std::to_string(i) +
                                         "; the pattern needs exactly one frame number, %d or "
                                         "%0Nd (e.g. frames/%04d.png), and %% for a '%'");
            width_ = width;
            found = true;
            i = end;
        }
        if (!found)
            throw std::runtime_error("image sequence '" + pattern_ + "': no frame number (%d or %0Nd) in the pattern");
    }
    std::string path(int i) const {
        std::string n = std::to_string(i);
        if (n.size() < static_cast<size_t>(width_)) n.insert(0, static_cast<size_t>(width_) - n.size(), '0');
        return prefix_ + n + suffix_;
    }
    std::string pattern_;
    std::string prefix_, suffix_;
    int width_ = 0;
    double fps_;
    int k_ = 0, first_ = 0;
};

// A single photo, played as a short clip so the tag stage sees its calibration frames.
class StillImageSource : public FrameSource {
public:
    StillImageSource(const std::string& path, int repeats, double fps) : path_(path), repeats_(repeats), fps_(fps) {
        image_ = cv::imread(path, cv::IMREAD_UNCHANGED);
        if (image_.empty()) throw std::runtime_error("cannot decode image file '" + path + "'");
    }
    bool read(Frame& out) override {
        if (k_ >= repeats_) return false;
        out.image = image_;
        out.index = k_;
        out.t_s = k_ / fps_;
        ++k_;
        return true;
    }
    std::string name() const override { return path_; }
    double nominal_fps() const override { return fps_; }

private:
    std::string path_;
    cv::Mat image_;
    int repeats_, k_ = 0;
    double fps_;
};

bool is_image_file(const std::string& p) {
    std::string e = fs::path(p).extension().string();
    for (auto& c : e) c = char(std::tolower(c));
    return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".pgm" || e == ".ppm" || e == ".tif" ||
           e == ".tiff";
}

bool is_integer(const std::string& s) {
    return !s.empty() && s.size() < 4 && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(c); });
}

// V4L2 webcam with the settings the tracker wants; every refused setting becomes a warning.
std::unique_ptr<FrameSource> open_camera(const std::string& spec, const CameraSettings& cs) {
    auto src = std::make_unique<CaptureSource>(spec, true, cs.fps);
    bool opened = false;
    if (is_integer(spec)) {
        opened = src->cap.open(std::stoi(spec), cv::CAP_V4L2);
    } else {
        if (!fs::exists(spec)) throw std::runtime_error("camera '" + spec + "' does not exist (no such device)");
        opened = src->cap.open(spec, cv::CAP_V4L2);
    }
    if (!opened || !src->cap.isOpened())
        throw std::runtime_error("cannot open camera '" + spec +
                                 "' with the V4L2 backend (busy, not a capture device, or no permission?)");
    auto& w = src->warnings;
    auto set = [&](int prop, double v, const char* what) {
        if (!src->cap.set(prop, v)) w.push_back(std::string("camera refused ") + what + " = " + std::to_string(v));
    };
    if (cs.mjpg) set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), "FOURCC MJPG");
    set(cv::CAP_PROP_FRAME_WIDTH, cs.width, "width");
    set(cv::CAP_PROP_FRAME_HEIGHT, cs.height, "height");
    set(cv::CAP_PROP_FPS, cs.fps, "fps");
    set(cv::CAP_PROP_BUFFERSIZE, cs.buffer_size, "buffer size");
    if (cs.exposure >= 0) {
        // OpenCV 4.6 V4L2: CAP_PROP_AUTO_EXPOSURE 3 = aperture priority (auto), 1 = manual.
        // Toggling through auto first resets drivers that ignore a direct switch to manual.
        set(cv::CAP_PROP_AUTO_EXPOSURE, 3, "auto exposure (3 = auto)");
        set(cv::CAP_PROP_AUTO_EXPOSURE, 1, "auto exposure (1 = manual)");
        set(cv::CAP_PROP_EXPOSURE, cs.exposure, "exposure");
        double got = src->cap.get(cv::CAP_PROP_EXPOSURE);
        if (std::fabs(got - cs.exposure) > 0.5) w.push_back("camera exposure reads back " + std::to_string(got));
    }
    double fps = src->cap.get(cv::CAP_PROP_FPS);
    if (fps > 0) src->set_fps(fps);
    int fourcc = int(src->cap.get(cv::CAP_PROP_FOURCC));
    if (cs.mjpg && fourcc != cv::VideoWriter::fourcc('M', 'J', 'P', 'G')) w.push_back("camera is not delivering MJPG");
    src->start_clock();
    return src;
}

}  // namespace

std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, const CameraSettings& cs,
                                               const ArenaSpec* arena, const SimSettings* sim) {
    if (spec.empty())
        throw std::runtime_error("no camera given (expected /dev/videoN, an index, a file, a pattern or sim)");
    if (spec == "sim") {
        ArenaSpec a = arena ? *arena : ArenaSpec::default_arena();
        SimSettings s = sim ? *sim : SimSettings{};
        return std::make_unique<SimFrameSource>(a, s);
    }
    if (is_integer(spec) || spec.rfind("/dev/video", 0) == 0) return open_camera(spec, cs);
    if (spec.find('%') != std::string::npos) return std::make_unique<ImageSequenceSource>(spec, cs.fps);
    if (!fs::exists(spec)) throw std::runtime_error("no such camera or file: '" + spec + "'");
    if (fs::is_directory(spec))
        throw std::runtime_error("'" + spec + "' is a directory; give an image pattern such as " + spec + "/%04d.png");
    if (is_image_file(spec)) return std::make_unique<StillImageSource>(spec, 10, cs.fps);
    auto src = std::make_unique<CaptureSource>(spec, false, 30);
    if (!src->cap.open(spec, cv::CAP_ANY) || !src->cap.isOpened())
        throw std::runtime_error("cannot decode video file '" + spec + "'");
    double fps = src->cap.get(cv::CAP_PROP_FPS);
    if (fps > 0 && fps < 1000) src->set_fps(fps);
    return src;
}

}  // namespace gl::vision
