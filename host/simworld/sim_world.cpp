#include "simworld/sim_world.h"

#include <poll.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/firmware.h"
#include "emulated_board.h"
#include "pseudo_terminal.h"
#include "vision/arena_spec.h"
#include "vision/arena_tracker.h"
#include "vision/virtual_camera.h"

#ifndef GAITLAB_SOURCE_DIR
#define GAITLAB_SOURCE_DIR "."
#endif

namespace gl::simworld {

std::string default_arena_file() { return std::string(GAITLAB_SOURCE_DIR) + "/config/arena.toml"; }

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The pty, counting the bytes the host sent (the silence guard's input).
class CountingTransport final : public emu::ByteTransport {
public:
    explicit CountingTransport(std::shared_ptr<emu::PseudoTerminal> pty) : pty_(std::move(pty)) {}
    size_t read_some(uint8_t* buf, size_t max) override {
        const size_t n = pty_->read_some(buf, max);
        rx_ += n;
        return n;
    }
    size_t write_some(const uint8_t* buf, size_t n) override { return pty_->write_some(buf, n); }
    void service() override { pty_->service(); }
    uint64_t rx_bytes() const { return rx_; }
    emu::PseudoTerminal& pty() { return *pty_; }

private:
    std::shared_ptr<emu::PseudoTerminal> pty_;
    uint64_t rx_ = 0;
};

vision::ArenaSpec load_arena_or_default(const std::string& file) {
    if (!file.empty()) return vision::load_arena(file);
    const std::string def = default_arena_file();
    std::error_code ec;
    if (std::filesystem::exists(def, ec)) return vision::load_arena(def);
    return vision::ArenaSpec::default_arena();
}

vision::VirtualCameraConfig camera_config(const SimCameraOptions& c, unsigned seed) {
    if (c.width < 64 || c.height < 48) throw std::invalid_argument("SimCameraOptions: width x height must be >= 64 x 48");
    if (!(c.fps > 0 && c.fps <= 1000)) throw std::invalid_argument("SimCameraOptions.fps must be in (0, 1000]");
    vision::VirtualCameraConfig vc;
    vc.intrinsics = vc.intrinsics.scaled_to({c.width, c.height});
    if (!c.distortion) vc.intrinsics.dist = cv::Mat::zeros(1, 5, CV_64F);
    vc.noise_sigma = c.noise_sigma;
    vc.dropout_probability = c.dropout_probability;
    vc.seed = seed;
    return vc;
}

twin::TwinOptions twin_options(const SimWorldOptions& o) {
    twin::TwinOptions t = o.twin;
    t.robot = o.robot;
    t.payload_g = o.payload_g;
    t.timestep_s = o.timestep_s;
    t.seed = o.seed;
    t.walls.enabled = o.walls;
    return t;
}

emu::EmulatorOptions board_options(const SimWorldOptions& o) {
    emu::EmulatorOptions e;
    e.eeprom_path = o.eeprom_path;
    e.clock = emu::ClockMode::stepped;
    e.power.supply_v = 5.0f;
    e.power.internal_ohm = 0.0f;  // the twin's bus voltage is fed in as the supply, already sagged
    e.power.seed = o.seed;
    e.shunt_ohm = static_cast<float>(o.twin.supply.shunt_ohm);
    e.uart.baud = o.baud;
    return e;
}

struct FrameJob {
    double t_s;
    double x_mm, y_mm;
};

}  // namespace

struct SimWorld::Impl {
    class Stream final : public vision::PoseStream {
    public:
        explicit Stream(Impl& w) : w_(w) {}
        bool next(vision::PoseSample& out, double timeout_s) override;
        void flush() override;

    private:
        Impl& w_;
    };

    explicit Impl(const SimWorldOptions& o)
        : opt(o),
          arena(load_arena_or_default(o.arena_file)),
          pty(std::make_shared<emu::PseudoTerminal>(o.pty_symlink)),
          transport(std::make_shared<CountingTransport>(pty)),
          board(std::make_unique<emu::EmulatedBoard>(board_options(o), transport)),
          twin(std::make_unique<twin::Twin>(twin_options(o))),
          stream(*this) {
        if (!(o.timestep_s > 0) || o.timestep_s > 0.01)
            throw std::invalid_argument("SimWorldOptions.timestep_s must be in (0, 0.01]");
        step_us = static_cast<uint64_t>(std::llround(o.timestep_s * 1e6));
        if (std::abs(step_us * 1e-6 - o.timestep_s) > 1e-9)
            throw std::invalid_argument("SimWorldOptions.timestep_s must be a whole number of microseconds");
        if (o.camera.enabled) {
            auto vc = camera_config(o.camera, o.seed);
            camera = std::make_unique<vision::VirtualCamera>(arena, vc);
            vision::ArenaTrackerConfig tc;
            tc.intrinsics = vc.intrinsics;  // a calibrated camera (gaitlab calibrate-camera)
            tracker = std::make_unique<vision::ArenaTracker>(arena, tc);
            frame_period_s = 1.0 / o.camera.fps;
        }
        board->ina219().set_current_source([this](uint64_t) { return static_cast<float>(current_ma); });
    }

    // ---- vision ----
    void process_frame(const FrameJob& j) {
        const auto t0 = Clock::now();
        cv::Mat img = camera->render(j.x_mm, j.y_mm, j.t_s);
        const auto t1 = Clock::now();
        vision::PoseSample s = tracker->process(img, j.t_s);
        const auto t2 = Clock::now();
        FrameRecord rec{j.t_s, s, j.x_mm, j.y_mm};
        if (frame_cb) frame_cb(rec);
        std::lock_guard l(pm);
        render_s += std::chrono::duration<double>(t1 - t0).count();
        track_s += std::chrono::duration<double>(t2 - t1).count();
        ++frames;
        if (s.valid) ++valid_samples;
        if (j.t_s >= flush_t) {
            poses.push_back(s);
            while (poses.size() > opt.max_queued_poses) {
                poses.pop_front();
                ++dropped_poses;
            }
        }
        vision_done_t = j.t_s;
        pcv.notify_all();
    }

    void vision_loop() {
        try {
            for (;;) {
                FrameJob j;
                {
                    std::unique_lock l(jm);
                    jcv.wait(l, [&] { return !jobs.empty() || vision_stop; });
                    if (jobs.empty()) return;
                    j = jobs.front();
                }
                process_frame(j);
                {
                    std::lock_guard l(jm);
                    jobs.pop_front();
                }
                jcv.notify_all();
            }
        } catch (const std::exception& e) {
            fail(std::string("vision: ") + e.what());
        }
    }

    void submit_frame(const FrameJob& j) {
        if (!opt.vision_thread) {
            const auto t0 = Clock::now();
            process_frame(j);
            ls.vision_inline_s += seconds_since(t0);
            return;
        }
        std::unique_lock l(jm);
        if (jobs.size() >= kPipelineDepth) {
            const auto t0 = Clock::now();
            jcv.wait(l, [&] { return jobs.size() < kPipelineDepth || vision_stop; });
            ls.vision_wait_s += seconds_since(t0);
        }
        jobs.push_back(j);
        jcv.notify_all();
    }

    // ---- the loop ----
    void apply_reset() {
        double x, y, h;
        {
            std::lock_guard l(reset_m);
            if (!reset_pending) return;
            reset_pending = false;
            x = reset_x, y = reset_y, h = reset_h;
        }
        uint16_t hold[9], now[9];
        for (uint8_t ch = 0; ch < 9; ++ch) {
            now[ch] = board->servos().commanded_us(ch);
            hold[ch] = now[ch] ? now[ch] : opt.robot.servo[ch].centre_us;
        }
        twin->set_servo_pulses(hold);
        twin->reset_pose(x, y, h, opt.settle_s);
        twin->set_servo_pulses(now);
        ++ls.resets;
        publish_truth();
    }

    // Every 64 steps: fallen? near the border while no trial runs? -> back to the start pose.
    void check_robot() {
        ls.fallen = twin->fallen();
        if (!opt.auto_recenter) return;
        const Firmware* fw = board->firmware();
        const bool in_trial = fw && fw->state() == proto::DeviceState::running_trial;
        if (in_trial) trial_seen = true;
        if (!fw || in_trial) return;
        const twin::LedPose p = twin->led_pose();
        const double m = opt.recenter_margin_mm;
        const bool near = p.x_mm < m || p.y_mm < m || p.x_mm > arena.length_mm - m || p.y_mm > arena.width_mm - m;
        const bool after_trial = trial_seen && opt.recenter_every_trial;
        trial_seen = false;
        if (!ls.fallen && !near && !after_trial) return;
        {
            std::lock_guard l(reset_m);
            if (reset_pending) return;
            reset_pending = true;
            reset_x = opt.start_x_mm, reset_y = opt.start_y_mm, reset_h = opt.start_heading_rad;
        }
        ++ls.recenters;
    }

    void publish_truth() {
        std::lock_guard l(truth_m);
        truth = twin->led_pose();
    }

    // Waits for host bytes (the master side readable) up to guard_wait_s; false on timeout.
    bool wait_for_host() {
        const auto t0 = Clock::now();
        ++ls.guard_waits;
        bool got = false;
        while (!stop_req.load()) {
            const double left = opt.guard_wait_s - seconds_since(t0);
            if (left <= 0) break;
            pollfd p{pty->master_fd(), POLLIN, 0};
            const int r = ::poll(&p, 1, std::max(1, std::min(50, static_cast<int>(left * 1000))));
            if (r > 0 && (p.revents & POLLIN)) {
                got = true;
                break;
            }
        }
        if (!got) ++ls.guard_timeouts;
        ls.guard_wait_s += seconds_since(t0);
        return got;
    }

    void loop() {
        try {
            const uint64_t guard_us = static_cast<uint64_t>(opt.guard_ms * 1000);
            uint64_t last_rx = transport->rx_bytes();
            uint64_t guard_point = board->now_us() + guard_us;
            uint64_t next_frame_k = 0;
            const auto origin = Clock::now() - std::chrono::microseconds(board->now_us());
            uint16_t pulses[9];
            while (!stop_req.load(std::memory_order_relaxed)) {
                apply_reset();
                uint64_t now = board->now_us();
                if (guard_us && now >= guard_point) {
                    if (!wait_for_host()) guard_point = now + guard_us;  // dead host: crawl on
                    else guard_point = now + 1000;  // bytes are waiting: read them in this step
                }
                auto t0 = Clock::now();
                board->advance_us(step_us);
                auto t1 = Clock::now();
                now = board->now_us();
                const uint64_t rx = transport->rx_bytes();
                if (rx != last_rx) {
                    ls.host_bytes += rx - last_rx;
                    last_rx = rx;
                    guard_point = now + guard_us;
                }
                for (uint8_t ch = 0; ch < 9; ++ch) pulses[ch] = board->servos().commanded_us(ch);
                twin->set_servo_pulses(pulses);
                twin->step(opt.timestep_s);
                current_ma = twin->servo_current_ma();
                board->ina219().set_supply_v(static_cast<float>(twin->bus_voltage_v()));
                auto t2 = Clock::now();
                ls.board_s += std::chrono::duration<double>(t1 - t0).count();
                ls.physics_s += std::chrono::duration<double>(t2 - t1).count();
                ++ls.physics_steps;
                now_us.store(now, std::memory_order_release);
                if (camera) {
                    const double t = now * 1e-6;
                    if (t + 1e-9 >= next_frame_k * frame_period_s) {
                        const twin::LedPose p = twin->led_pose();
                        {
                            std::lock_guard l(truth_m);
                            truth = p;
                        }
                        submit_frame({t, p.x_mm, p.y_mm});
                        ++next_frame_k;
                    }
                } else if ((ls.physics_steps & 15) == 0) {
                    publish_truth();
                    pcv.notify_all();
                }
                if (opt.realtime) {
                    const auto t3 = Clock::now();
                    std::this_thread::sleep_until(origin + std::chrono::microseconds(now));
                    ls.pace_wait_s += seconds_since(t3);
                }
                if ((ls.physics_steps & 63) == 0) {
                    check_robot();
                    std::lock_guard l(stats_m);
                    shared_ls = ls;
                }
            }
        } catch (const std::exception& e) {
            fail(e.what());
        }
        std::lock_guard l(stats_m);
        shared_ls = ls;
    }

    void fail(const std::string& why) {
        {
            std::lock_guard l(err_m);
            if (error.empty()) error = why;
        }
        stop_req.store(true);
        {
            std::lock_guard l(jm);
            vision_stop = true;
        }
        jcv.notify_all();
        {
            std::lock_guard l(pm);
            ended = true;
        }
        pcv.notify_all();
    }

    double now_s() const { return now_us.load(std::memory_order_acquire) * 1e-6; }

    static constexpr size_t kPipelineDepth = 4;

    SimWorldOptions opt;
    vision::ArenaSpec arena;
    std::shared_ptr<emu::PseudoTerminal> pty;
    std::shared_ptr<CountingTransport> transport;
    std::unique_ptr<emu::EmulatedBoard> board;
    std::unique_ptr<twin::Twin> twin;
    std::unique_ptr<vision::VirtualCamera> camera;
    std::unique_ptr<vision::ArenaTracker> tracker;
    double frame_period_s = 0;
    uint64_t step_us = 1000;
    bool trial_seen = false;  // a trial ran since the last check (loop thread only)
    double current_ma = 0;  // loop thread only (the INA219 source runs inside advance_us)

    std::thread loop_thread, vision_thread;
    std::atomic<bool> stop_req{false};
    std::atomic<uint64_t> now_us{0};
    bool started = false;
    Clock::time_point wall0;

    // Loop stats (loop thread), copied to shared_ls now and then.
    struct LoopStats {
        uint64_t physics_steps = 0;
        double board_s = 0, physics_s = 0, vision_inline_s = 0, vision_wait_s = 0, guard_wait_s = 0, pace_wait_s = 0;
        uint64_t guard_waits = 0, guard_timeouts = 0, host_bytes = 0, resets = 0, recenters = 0;
        bool fallen = false;
    } ls, shared_ls;
    mutable std::mutex stats_m;

    // Vision pipeline.
    std::mutex jm;
    std::condition_variable jcv;
    std::deque<FrameJob> jobs;
    bool vision_stop = false;
    std::function<void(const FrameRecord&)> frame_cb;

    // Pose queue (also vision stats).
    mutable std::mutex pm;
    std::condition_variable pcv;
    std::deque<vision::PoseSample> poses;
    double flush_t = -std::numeric_limits<double>::infinity();
    double vision_done_t = -std::numeric_limits<double>::infinity();
    bool ended = false;
    uint64_t frames = 0, valid_samples = 0, dropped_poses = 0;
    double render_s = 0, track_s = 0;

    std::mutex reset_m;
    bool reset_pending = false;
    double reset_x = 0, reset_y = 0, reset_h = 0;

    mutable std::mutex truth_m;
    twin::LedPose truth{};

    mutable std::mutex err_m;
    std::string error;

    Stream stream;
};

bool SimWorld::Impl::Stream::next(vision::PoseSample& out, double timeout_s) {
    std::unique_lock l(w_.pm);
    const double deadline = w_.now_s() + std::max(0.0, timeout_s);
    for (;;) {
        if (!w_.poses.empty()) {
            out = w_.poses.front();
            w_.poses.pop_front();
            return true;
        }
        if (w_.ended || !w_.started) return false;
        // No sample will come for times up to the deadline once the vision has done a frame
        // past it (frames are processed in order); without a camera, once the clock passed it.
        if (w_.camera ? w_.vision_done_t >= deadline : w_.now_s() >= deadline) return false;
        w_.pcv.wait_for(l, std::chrono::milliseconds(20));
    }
}

void SimWorld::Impl::Stream::flush() {
    std::lock_guard l(w_.pm);
    w_.poses.clear();
    w_.flush_t = w_.now_s();  // frames in flight that were taken before now are dropped too
}

SimWorld::SimWorld(const SimWorldOptions& options) : opt_(options), impl_(std::make_unique<Impl>(options)) {}

SimWorld::~SimWorld() { stop(); }

void SimWorld::start() {
    auto& w = *impl_;
    if (w.started) throw std::logic_error("SimWorld::start: already started");
    w.board->boot();
    // The experimenter puts the robot down at the start pose, standing; the board is limp until
    // the host asks for a pose (HOLD_POSE / START_TRIAL), as on the real robot.
    {
        std::lock_guard l(w.reset_m);
        w.reset_pending = true;
        w.reset_x = opt_.start_x_mm, w.reset_y = opt_.start_y_mm, w.reset_h = opt_.start_heading_rad;
    }
    w.apply_reset();
    {
        std::lock_guard l(w.pm);
        w.started = true;
    }
    w.wall0 = Clock::now();
    if (w.camera && opt_.vision_thread) w.vision_thread = std::thread([&w] { w.vision_loop(); });
    w.loop_thread = std::thread([&w] { w.loop(); });
}

void SimWorld::stop() {
    auto& w = *impl_;
    w.stop_req.store(true);
    if (w.loop_thread.joinable()) w.loop_thread.join();
    {
        std::lock_guard l(w.jm);
        w.vision_stop = true;  // the frames already queued are still processed
    }
    w.jcv.notify_all();
    if (w.vision_thread.joinable()) w.vision_thread.join();
    {
        std::lock_guard l(w.pm);
        w.ended = true;
    }
    w.pcv.notify_all();
}

bool SimWorld::running() const {
    return impl_->loop_thread.joinable() && !impl_->stop_req.load();
}

std::string SimWorld::error() const {
    std::lock_guard l(impl_->err_m);
    return impl_->error;
}

std::string SimWorld::port_path() const { return impl_->pty->slave_path(); }
vision::PoseStream& SimWorld::poses() { return impl_->stream; }
double SimWorld::time_s() const { return impl_->now_s(); }

bool SimWorld::wait_until(double t_s, double wall_timeout_s) const {
    const auto t0 = Clock::now();
    while (impl_->now_s() < t_s) {
        if (!running() || seconds_since(t0) > wall_timeout_s) return false;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return true;
}

void SimWorld::reset_robot(double x_mm, double y_mm, double heading_rad) {
    auto& w = *impl_;
    {
        std::lock_guard l(w.reset_m);
        w.reset_pending = true;
        w.reset_x = x_mm, w.reset_y = y_mm, w.reset_h = heading_rad;
    }
    if (!running()) w.apply_reset();
}

twin::LedPose SimWorld::led_truth() const {
    std::lock_guard l(impl_->truth_m);
    return impl_->truth;
}

void SimWorld::on_frame(std::function<void(const FrameRecord&)> cb) {
    if (running()) throw std::logic_error("SimWorld::on_frame: set it before start()");
    impl_->frame_cb = std::move(cb);
}

SimStats SimWorld::stats() const {
    const auto& w = *impl_;
    SimStats s;
    Impl::LoopStats l;
    {
        std::lock_guard g(w.stats_m);
        l = w.shared_ls;
    }
    s.sim_time_s = w.now_s();
    s.wall_s = w.started ? seconds_since(w.wall0) : 0;
    s.speedup = s.wall_s > 0 ? s.sim_time_s / s.wall_s : 0;
    s.physics_steps = l.physics_steps;
    s.steps_per_s = s.wall_s > 0 ? l.physics_steps / s.wall_s : 0;
    s.board_s = l.board_s;
    s.physics_s = l.physics_s;
    s.vision_inline_s = l.vision_inline_s;
    s.vision_wait_s = l.vision_wait_s;
    s.guard_wait_s = l.guard_wait_s;
    s.pace_wait_s = l.pace_wait_s;
    s.guard_waits = l.guard_waits;
    s.guard_timeouts = l.guard_timeouts;
    s.host_bytes = l.host_bytes;
    s.resets = l.resets;
    s.recenters = l.recenters;
    s.fallen = l.fallen;
    std::lock_guard g(w.pm);
    s.frames = w.frames;
    s.valid_samples = w.valid_samples;
    s.frames_per_s = s.wall_s > 0 ? w.frames / s.wall_s : 0;
    s.render_ms = w.frames ? 1000 * w.render_s / w.frames : 0;
    s.track_ms = w.frames ? 1000 * w.track_s / w.frames : 0;
    s.dropped_poses = w.dropped_poses;
    return s;
}

twin::Twin& SimWorld::twin() { return *impl_->twin; }
emu::EmulatedBoard& SimWorld::board() { return *impl_->board; }

}  // namespace gl::simworld
