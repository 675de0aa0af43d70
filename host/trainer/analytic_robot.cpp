#include "trainer/analytic_robot.h"
#include <cmath>
#include "trainer/rng.h"

namespace gl::trainer {
namespace {

uint64_t mix(uint64_t h, uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h * 0xbf58476d1ce4e5b9ULL;
}

double gauss(Rng& r) {  // Box-Muller on our own uniform draws (reproducible everywhere)
    double u1 = 1.0 - r.uniform01(), u2 = r.uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

AnalyticGaitModel analytic_gait_model(const Genes& g) {
    double mean_duty = 0, spread = 0;
    for (std::size_t leg = 0; leg < 4; ++leg) mean_duty += g.duty(leg) / 4;
    // Footfall spread: legs evenly spread around the cycle push continuously.
    double cx = 0, cy = 0;
    for (std::size_t leg = 0; leg < 4; ++leg) {
        cx += std::cos(2 * M_PI * g.phase(leg));
        cy += std::sin(2 * M_PI * g.phase(leg));
    }
    spread = 1.0 - std::hypot(cx, cy) / 4.0;  // 1: spread, 0: all in phase
    const double duty_eff = std::exp(-std::pow((mean_duty - 0.6) / 0.25, 2));
    const double back = 1.0 + 0.4 * g.duty(4) * std::sin(M_PI * g.duty(4)) * std::cos(2 * M_PI * g.phase(4));
    AnalyticGaitModel m;
    m.speed_mm_s = g.L_mm() * 1000.0 / g.T_ms() * (0.2 + 0.8 * duty_eff) * (0.3 + 0.7 * spread) * back;
    m.curvature_per_mm = 0.004 * ((g.duty(0) + g.duty(1)) - (g.duty(2) + g.duty(3)));
    m.power_mw = 800 + 1500 * mean_duty + 600 * g.duty(4) + 2000 * 100.0 / g.T_ms();
    return m;
}

void AnalyticRobot::start_trial(int cycles, int direction) {
    ++trials_started_;
    uint64_t key = 0x5eed;
    for (std::size_t i = 0; i < kGeneCount; ++i) key = mix(key, static_cast<uint64_t>(genes_[i] * 1e9));
    key = mix(mix(mix(key, static_cast<uint64_t>(label_.gait)), static_cast<uint64_t>(label_.repeat)),
              static_cast<uint64_t>(label_.attempt));
    rng_ = Rng(key);
    Rng& rng = rng_;
    fault_ = Fault::none;
    if (opt_.fail_one_in > 0 && label_.attempt == 1 && rng.index(static_cast<std::size_t>(opt_.fail_one_in)) == 0)
        fault_ = static_cast<Fault>(1 + rng.index(3));

    const AnalyticGaitModel m = analytic_gait_model(genes_);
    trial_s_ = cycles * genes_.T_ms() / 1000.0;
    const double speed = m.speed_mm_s < 2.0 ? 0.0 : m.speed_mm_s;  // too feeble to move: stands still
    speed_mm_s_ = speed;
    curvature_per_mm_ = m.curvature_per_mm;
    direction_ = direction > 0 ? 1 : -1;
    samples_.clear();
    clean_.clear();
    cursor_ = 0;
    stopped_at_s_ = -1;
    running_ = true;
    if (steer_left_ != 100 || steer_right_ != 100) return steered_track(0);
    const double dt = 1.0 / opt_.fps;
    const double heading0 = direction > 0 ? 0.0 : M_PI;
    const int n = static_cast<int>(std::ceil((trial_s_ + 1.0) * opt_.fps));
    for (int i = 0; i <= n; ++i) {
        const double t = i * dt;
        const double s = speed * std::min(t, trial_s_);  // arc length so far
        const double k = m.curvature_per_mm;
        double x, y;
        if (std::fabs(k) < 1e-9) {
            x = s * std::cos(heading0);
            y = s * std::sin(heading0);
        } else {
            x = (std::sin(heading0 + k * s) - std::sin(heading0)) / k;
            y = (std::cos(heading0) - std::cos(heading0 + k * s)) / k;
        }
        clean_.push_back({x, y, k * s});  // the nose turns as the path does, either direction
        vision::PoseSample p;
        p.t_s = 100.0 + t;  // the camera's clock is not the trial's
        p.x_mm = opt_.start_x_mm + x + opt_.jitter_mm * gauss(rng);
        p.y_mm = opt_.start_y_mm + y + opt_.jitter_mm * gauss(rng);
        p.valid = !(fault_ == Fault::tracking && t > 0.3 * trial_s_ && t < 0.3 * trial_s_ + 1.5);
        samples_.push_back(p);
    }
}

void AnalyticRobot::steered_track(std::size_t from) {
    const double dt = 1.0 / opt_.fps;
    const std::size_t n = static_cast<std::size_t>(std::ceil((trial_s_ + 1.0) * opt_.fps));
    samples_.resize(from);
    clean_.resize(from);
    // Each side's feet at direction x scale x the gait's speed; the body at their mean along its
    // heading (the gait's own curvature acts over the distance walked), turning at their
    // difference over the track width (clockwise when the left side is faster).
    const double vl = direction_ * speed_mm_s_ * steer_left_ / 100.0;
    const double vr = direction_ * speed_mm_s_ * steer_right_ / 100.0;
    const double v = 0.5 * (vl + vr);  // along the body's nose
    const double omega = (vr - vl) / kTrackWidthMm + curvature_per_mm_ * std::fabs(v);
    // The nose's heading (a backward trial travels at heading + pi).
    const Clean c = from > 0 ? clean_.back() : Clean{0, 0, 0};
    double heading = c.heading, x = c.x, y = c.y;
    for (std::size_t i = from; i <= n; ++i) {
        const double t = static_cast<double>(i) * dt;
        if (i > 0 && t - dt < trial_s_) {
            const double h = std::min(dt, trial_s_ - (t - dt));  // the part of this step inside the trial
            if (std::fabs(omega) < 1e-12) {
                x += v * h * std::cos(heading);
                y += v * h * std::sin(heading);
            } else {
                x += v / omega * (std::sin(heading + omega * h) - std::sin(heading));
                y += v / omega * (std::cos(heading) - std::cos(heading + omega * h));
            }
            heading += omega * h;
        }
        clean_.push_back({x, y, heading});
        vision::PoseSample p;
        p.t_s = 100.0 + t;
        p.x_mm = opt_.start_x_mm + x + opt_.jitter_mm * gauss(rng_);
        p.y_mm = opt_.start_y_mm + y + opt_.jitter_mm * gauss(rng_);
        p.valid = !(fault_ == Fault::tracking && t > 0.3 * trial_s_ && t < 0.3 * trial_s_ + 1.5);
        samples_.push_back(p);
    }
}

void AnalyticRobot::set_steering(double left_pct, double right_pct) {
    check_steering(left_pct, right_pct);
    steer_left_ = left_pct;
    steer_right_ = right_pct;
    if (running_ && cursor_ > 0 && cursor_ < samples_.size()) steered_track(cursor_);
}

bool AnalyticRobot::next(vision::PoseSample& out, double) {
    if (!running_ || cursor_ >= samples_.size()) return false;
    out = samples_[cursor_++];
    return true;
}

void AnalyticRobot::stop() noexcept {
    if (running_ && stopped_at_s_ < 0 && cursor_ > 0) stopped_at_s_ = samples_[cursor_ - 1].t_s - samples_.front().t_s;
    running_ = false;
    steer_left_ = steer_right_ = 100;
}

TrialOutcome AnalyticRobot::wait_trial_done(double) {
    if (fault_ == Fault::link) {
        running_ = false;
        throw TrialFailure("link lost: no TRIAL_DONE (simulated)");
    }
    const double duration = stopped_at_s_ >= 0 ? stopped_at_s_ : trial_s_;
    running_ = false;
    steer_left_ = steer_right_ = 100;  // the end of the trial (the firmware's rule)
    TrialOutcome o;
    const AnalyticGaitModel m = analytic_gait_model(genes_);
    o.duration_s = duration;
    o.energy_mj = m.power_mw * duration;
    o.charge_mas = o.energy_mj / 6.0;  // 6 V servo supply
    o.end_reason = stopped_at_s_ >= 0 ? "stopped" : "cycles_done";
    o.telemetry = "analytic model: mean power " + std::to_string(static_cast<int>(m.power_mw)) + " mW";
    if (fault_ == Fault::battery) o.failure = "battery low: 5.4 V (simulated)";
    return o;
}

}  // namespace gl::trainer
