// An analytic, deterministic stand-in for the robot and the overhead tracker, for dry runs of
// the training loop and for the kill/resume tests. It is a model, not physics: walking speed
// grows with stride/period, peaks for duty factors near 0.6 and for well spread footfalls, the
// active back adds speed; unequal left/right duty factors curve the path; power grows with duty
// and back use. Steering (set_steering) is a differential drive: each side's feet move at the
// gait's speed times its scale, on tracks kTrackWidthMm apart, so the body advances at the mean
// of the two and turns at their difference over the track width (100/-100 turns in place).
// The camera adds seeded Gaussian jitter (0.5 mm) at 30 fps. Every outcome is a
// pure function of (genes, TrialLabel), so a killed and resumed session sees the same world.
// Optionally it injects measurement failures (tracking lost, link lost, low battery) on first
// attempts, to exercise the retry path.
#pragma once
#include <cstdint>
#include <vector>
#include "trainer/rng.h"
#include "trainer/robot_interface.h"
#include "trainer/track.h"
#include "vision/pose_stream.h"

namespace gl::trainer {

struct AnalyticRobotOptions {
    double fps = 30;
    double jitter_mm = 0.5;
    int fail_one_in = 0;  // 0: never; n: about one first attempt in n fails
    double start_x_mm = 300, start_y_mm = 200;
};

// Model figures for one gait (exposed for tests).
struct AnalyticGaitModel {
    double speed_mm_s;
    double curvature_per_mm;
    double power_mw;
};
AnalyticGaitModel analytic_gait_model(const Genes& g);

class AnalyticRobot : public TrialRobot, public vision::PoseStream {
public:
    explicit AnalyticRobot(AnalyticRobotOptions opt = {}) : opt_(opt) {}

    // TrialRobot
    void label(const TrialLabel& l) override { label_ = l; }
    void hold_start_pose(double) override {}
    void set_gait(const Genes& g) override { genes_ = g; }
    void start_trial(int cycles, int direction) override;
    TrialOutcome wait_trial_done(double timeout_s) override;
    void stop() noexcept override;
    // Before start_trial: the whole trial; during it: the rest of the track from the last sample
    // taken (next()). The end of a trial restores 100/100.
    void set_steering(double left_pct, double right_pct) override;
    // The distance between the left and the right feet's tracks of the differential drive (the
    // twin's body width).
    static constexpr double kTrackWidthMm = 80.0;

    // PoseStream
    bool next(vision::PoseSample& out, double timeout_s) override;
    void flush() override {}

    int trials_started() const { return trials_started_; }

private:
    enum class Fault { none, tracking, link, battery };
    // The noise-free pose at every sample (the nose's heading in radians, counter-clockwise).
    struct Clean {
        double x, y, heading;
    };
    // Samples from index `from` on (from > 0: clean_[from - 1] is where they continue) under the
    // steering in force, noise from rng_.
    void steered_track(std::size_t from);
    Rng rng_;
    std::vector<Clean> clean_;
    double speed_mm_s_ = 0, curvature_per_mm_ = 0;
    int direction_ = 1;
    double steer_left_ = 100, steer_right_ = 100;
    AnalyticRobotOptions opt_;
    TrialLabel label_;
    Genes genes_;
    Track samples_;
    std::size_t cursor_ = 0;
    double trial_s_ = 0, stopped_at_s_ = -1;
    bool running_ = false;
    Fault fault_ = Fault::none;
    int trials_started_ = 0;
};

}  // namespace gl::trainer
