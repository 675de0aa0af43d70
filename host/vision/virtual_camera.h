// The virtual camera: renders 8-bit frames of the arena as the overhead webcam would see them,
// with real tag36h11 tags (the real AprilTag detector finds them), the IR LED as a blurred
// spot at its height above the floor, sensor noise, lens distortion, optional reflections and
// second bright spots, LED dropouts, and the ground truth of each frame. Deterministic for a
// given seed. Used by the tests, the benchmark, `--camera sim` and the physics twin.
// Threads: one caller at a time; with VirtualCameraConfig::noise_ahead the camera has its own
// worker thread, which touches only its own generator and buffers (class Ahead in the .cpp).
#pragma once
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <utility>
#include <vector>

#include "vision/arena_spec.h"
#include "vision/camera_model.h"
#include "vision/camera_pose.h"

namespace gl::vision {

// An extra bright spot: a reflection of the LED (follows it at an offset on the floor), a fixed
// light (a second LED, a lamp glint, a static reflection) or, with a velocity, a moving
// distractor (a hand, a phone screen) seen from t_on_s to t_off_s.
struct ExtraSpot {
    bool follows_led = true;
    double x_mm = 0, y_mm = 0, z_mm = 0;  // offset from the LED's floor point if follows_led
    double sigma_px = 4;
    double peak = 60;                         // grey levels above the background at the spot's centre
    double vx_mm_s = 0, vy_mm_s = 0;          // not follows_led: at (x + vx t, y + vy t, z)
    double t_on_s = -1e300, t_off_s = 1e300;  // visible for t_on_s <= t < t_off_s
};

// The LED's look on the sensor. peak + floor above 255 clips the core (a saturated spot);
// blooming adds a broad halo of bloom_fraction * peak; exposure_s > 0 streaks the spot along
// its motion over the exposure, centred on the frame time.
struct LedLook {
    double sigma_px = 1.4;  // blur of the LED image
    double peak = 170;      // grey levels above the floor at the spot's centre
    double bloom_fraction = 0;
    double bloom_sigma_px = 0;  // 0: 4 x sigma_px
    double exposure_s = 0;
};

// A look from its figures (the halo's width left at its default).
LedLook led_look(double sigma_px, double peak, double bloom_fraction = 0, double exposure_s = 0);

// A plausible LED look drawn from `seed` for a camera `width` px wide: sigma 1-3 px at 640x480
// (scaled with the width), peak 80-600 grey levels log-uniform (a clipped core above ~180),
// blooming (5-15 %) half the time, exposure 0-10 ms.
LedLook random_led_look(unsigned seed, int width);

struct VirtualCameraConfig {
    Intrinsics intrinsics = default_intrinsics();
    double distance_mm = 1000;  // camera to the arena centre
    double tilt_deg = 4;
    double roll_deg = 1.5;
    cv::Vec2d look_at_mm{300, 200};
    double led_sigma_px = 1.4;  // blur of the LED image (LedLook::sigma_px)
    double led_peak = 170;      // LedLook::peak
    double led_bloom_fraction = 0;
    double led_bloom_sigma_px = 0;
    double exposure_s = 0;
    double noise_sigma = 2.0;  // sensor noise, grey levels
    float floor_grey = 70;     // fabric, with a gentle illumination gradient
    float tag_black = 20, tag_white = 190;
    float outside_grey = 40;  // beyond the arena fabric
    std::vector<ExtraSpot> extra_spots;
    double dropout_probability = 0;                       // LED hidden in a frame (occlusion by the robot, blink)
    std::vector<std::pair<double, double>> led_hidden_s;  // [from, to) windows with the LED hidden
    unsigned seed = 1;
    // Draw each frame's random part (sensor noise, dropout) on a worker thread, one frame ahead,
    // while the caller does other work between frames. It does not depend on the LED, so the
    // frames are the same as without (bit for bit, for a seed); render() then only draws the
    // spots and waits for the worker if it is not done yet.
    bool noise_ahead = false;
    // 0: each frame's sensor noise is drawn afresh (cv::randn over the whole frame, ~3/4 of a
    // render). N > 0: a pool of N + 1 frames' worth of the same Gaussian noise is drawn once,
    // and each frame's noise is the frame-sized run of it at an offset drawn from the seed: every
    // pixel's noise is still N(0, noise_sigma), white across the frame, and two frames share
    // noise only as a copy shifted by a random number of pixels, for ~1/10 of the render cost.
    int noise_pool_frames = 0;

    static Intrinsics default_intrinsics();  // 640x480, f = 800 px, moderate barrel distortion
    CameraPose pose() const;
    LedLook led_look() const;
    void set_led_look(const LedLook& look);
};

struct RenderTruth {
    double t_s = 0;
    double led_x_mm = 0, led_y_mm = 0;  // the LED's floor projection (what the tracker reports)
    cv::Point2d led_px{-1, -1};         // where the LED's centre is imaged (distorted pixels)
    bool led_visible = false;           // in the image and not dropped out
};

class VirtualCamera {
public:
    VirtualCamera(const ArenaSpec& arena, const VirtualCameraConfig& cfg);
    ~VirtualCamera();  // stops the noise_ahead worker
    VirtualCamera(VirtualCamera&&);
    VirtualCamera& operator=(VirtualCamera&&);
    // Renders one CV_8UC1 frame with the LED at (led_x_mm, led_y_mm, arena.led_height_mm).
    cv::Mat render(double led_x_mm, double led_y_mm, double t_s, RenderTruth* truth = nullptr);
    // The static scene (floor and tags) without LED or noise, as CV_32F.
    const cv::Mat& background() const { return background_; }
    // Where a world point is imaged (distorted pixel coordinates).
    cv::Point2d project(const cv::Vec3d& world_mm) const;
    const ArenaSpec& arena() const { return arena_; }
    const VirtualCameraConfig& config() const { return cfg_; }
    const CameraPose& pose() const { return pose_; }

    // The random part of one frame, drawn in frame order from the seed: whether the LED drops
    // out, the sensor noise (CV_32F; with noise_pool_frames a view into the pool) and the
    // background with that noise as the sensor gives it (CV_8U), and the state the drawing
    // thread's cv::theRNG() is left in (fresh noise only).
    struct FrameRandom {
        bool dropped = false;
        cv::Mat noise, base;
        uint64_t cv_rng_state = 0;
    };

private:
    class Ahead;
    // Adds the spot to work_ (which is the background outside dirty_) and its pixels to dirty_.
    void add_spot(cv::Point2d c, double sigma, double peak);
    // The LED from a to b (a streak; a == b: a spot) with its halo.
    void add_led(cv::Point2d a, cv::Point2d b);
    void draw_random(FrameRandom& r);  // the next frame's, from rng_

    ArenaSpec arena_;
    VirtualCameraConfig cfg_;
    CameraPose pose_;
    cv::Mat background_;
    cv::Mat work_;                  // background_ + the spots of the frame being rendered
    std::vector<cv::Rect> dirty_;   // where work_ differs from background_
    std::mt19937 rng_;              // the frames' random parts (the worker's with noise_ahead)
    FrameRandom random_;            // the current frame's
    cv::Mat noise_pool_;            // noise_pool_frames: 1 x (N + 1) frames of noise, CV_32F
    std::unique_ptr<Ahead> ahead_;  // noise_ahead: the worker drawing the next frame's
    double last_x_ = 0, last_y_ = 0, last_t_ = -1e300;
};

}  // namespace gl::vision
