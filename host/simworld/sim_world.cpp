// SimWorld: builds the parts of the sim world and runs their threads. The parts, one job each:
//   lockstep_loop    the loop thread: board, twin and INA219 in lock step, frame timing, pacing
//   host_guard       the host-silence guard on the loop's clock (and the byte-counting port)
//   lockstep_link    lock-step mode: the host's waits run the loop (link::LinkDriver)
//   experimenter     carrying the robot back to a pose (on request, auto recenter)
//   fault_injector   the fault plan (sim_faults.h) acting on board, pty, twin and camera
//   vision_pipeline  virtual camera + tracker, inline or on the vision thread
//   pose_queue       the PoseStream of tracked samples, in virtual time
//   virtual_clock    board time for every thread
//   sim_stats        the loop's counters, what it publishes (counters, LED pose), SimStats
//
// Threads: in lock-step mode all of it on the owner's thread (there is no loop or vision thread).
// Otherwise: the constructor, start(), stop(), on_frame(), twin() and board() on the owner's
// thread; the loop thread (and the vision thread) run from start() to stop(); the rest of the
// API from any thread. The state kept here: stop_req (atomic; set by stop() and by a failure
// on the loop or vision thread), the first error (written once, then only read: no lock),
// started, wall0 and cpu0 (set by start() before the threads exist).
#include "simworld/sim_world.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "emulated_board.h"
#include "pseudo_terminal.h"
#include "simworld/experimenter.h"
#include "simworld/fault_injector.h"
#include "simworld/host_guard.h"
#include "simworld/lockstep_link.h"
#include "simworld/lockstep_loop.h"
#include "simworld/pose_queue.h"
#include "simworld/sim_stats.h"
#include "simworld/virtual_clock.h"
#include "simworld/vision_pipeline.h"
#include "vision/arena_spec.h"

#ifndef GAITLAB_SOURCE_DIR
#define GAITLAB_SOURCE_DIR "."
#endif

namespace gl::simworld {

std::string default_arena_file() { return std::string(GAITLAB_SOURCE_DIR) + "/config/arena.toml"; }

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// User + system CPU time of the process, every thread.
double process_cpu_s() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

vision::ArenaSpec load_arena_or_default(const std::string& file) {
    if (!file.empty()) return vision::load_arena(file);
    const std::string def = default_arena_file();
    std::error_code ec;
    if (std::filesystem::exists(def, ec)) return vision::load_arena(def);
    return vision::ArenaSpec::default_arena();
}

twin::TwinOptions twin_options(const SimWorldOptions& o) {
    twin::TwinOptions t = o.twin;
    t.robot = o.robot;
    t.payload_g = o.payload_g;
    t.timestep_s = o.timestep_s;
    t.seed = o.seed;
    t.walls.enabled = o.walls;
    t.battery = o.faults.battery;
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
    const SimFaultOptions& f = o.faults;
    e.uart.rx_faults = {f.to_board_drop, f.to_board_corrupt, o.seed * 2 + 1};
    e.uart.tx_faults = {f.to_host_drop, f.to_host_corrupt, o.seed * 2 + 2};
    return e;
}

void check_timestep(double timestep_s) {
    if (!(timestep_s > 0) || timestep_s > 0.01)
        throw std::invalid_argument("SimWorldOptions.timestep_s must be in (0, 0.01]");
    const auto step_us = static_cast<uint64_t>(std::llround(timestep_s * 1e6));
    if (std::abs(step_us * 1e-6 - timestep_s) > 1e-9)
        throw std::invalid_argument("SimWorldOptions.timestep_s must be a whole number of microseconds");
}

// The first failure's text: written once (by the loop or the vision thread), then only read.
class FirstError {
public:
    void set(const std::string& why) {
        std::call_once(once_, [&] {
            text_ = why;
            set_.store(true, std::memory_order_release);
        });
    }
    std::string get() const { return set_.load(std::memory_order_acquire) ? text_ : std::string(); }

private:
    std::once_flag once_;
    std::atomic<bool> set_{false};
    std::string text_;
};

}  // namespace

struct SimWorld::Impl {
    explicit Impl(const SimWorldOptions& o)
        : opt(o),
          arena(load_arena_or_default(o.arena_file)),
          transport(std::make_shared<CountingTransport>(o.lockstep ? WirePort::make_wire(0)
                                                                   : WirePort::make_pty(o.pty_symlink))),
          board(std::make_unique<emu::EmulatedBoard>(board_options(o), transport)),
          twin(std::make_unique<twin::Twin>(twin_options(o))),
          poses(clock, o.camera.enabled, o.max_queued_poses,
                FrameDelivery(o.camera.delivery, o.seed, 1.0 / o.camera.fps)),
          experimenter(opt, arena, *board, *twin),
          faults(opt, *board, *twin, *transport, poses),
          guard(o.lockstep ? 0.0 : o.guard_ms, o.guard_wait_s, *transport, stop_req) {
        check_timestep(o.timestep_s);
        if (o.lockstep && o.realtime)
            throw std::invalid_argument("SimWorldOptions: lockstep and realtime exclude each other");
        if (o.camera.enabled)
            vision = std::make_unique<VisionPipeline>(arena, o.camera, o.seed, o.vision_thread && !o.lockstep, poses,
                                                      [this](const std::string& why) { fail(why); });
        if (o.lockstep) {
            link = std::make_unique<LockstepLink>(clock, *transport, [this] { return step_lockstep(); });
            poses.drive_with(link.get());
        }
        loop = std::make_unique<LockstepLoop>(opt, *board, *twin, guard, experimenter, faults, vision.get(), poses,
                                              clock, report, stop_req);
    }

    // The loop or the vision thread died: the world stops, and poses().next() returns false.
    void fail(const std::string& why) {
        error.set(why);
        stop_req.store(true);
        if (vision) vision->halt();
        poses.close();
    }

    // Lock-step: one step on the host's thread; false once the world stopped or failed.
    bool step_lockstep() {
        if (!started || stop_req.load()) return false;
        try {
            loop->step();
        } catch (const std::exception& e) {
            fail(e.what());
            loop->publish_stats();
            return false;
        }
        return true;
    }

    void run_loop() {
        try {
            loop->run();
        } catch (const std::exception& e) {
            fail(e.what());
        }
        loop->publish_stats();
    }

    SimWorldOptions opt;
    vision::ArenaSpec arena;
    std::shared_ptr<CountingTransport> transport;  // over the pty (the fault injector may replace it)
    std::unique_ptr<emu::EmulatedBoard> board;
    std::unique_ptr<twin::Twin> twin;
    std::atomic<bool> stop_req{false};
    VirtualClock clock;
    LoopReport report;
    PoseQueue poses;
    Experimenter experimenter;
    FaultInjector faults;
    HostSilenceGuard guard;
    std::unique_ptr<VisionPipeline> vision;  // null: camera off
    std::unique_ptr<LockstepLoop> loop;
    std::unique_ptr<LockstepLink> link;  // lock-step mode only
    std::thread loop_thread;
    FirstError error;
    bool started = false;
    Clock::time_point wall0;
    double cpu0 = 0;  // process_cpu_s() at start()
};

SimWorld::SimWorld(const SimWorldOptions& options) : opt_(options), impl_(std::make_unique<Impl>(options)) {}

SimWorld::~SimWorld() { stop(); }

void SimWorld::start() {
    auto& w = *impl_;
    if (w.started) throw std::logic_error("SimWorld::start: already started");
    w.board->boot();
    // The experimenter puts the robot down at the start pose, standing; the board is limp until
    // the host asks for a pose (HOLD_POSE / START_TRIAL), as on the real robot.
    w.experimenter.request(opt_.start_x_mm, opt_.start_y_mm, opt_.start_heading_rad, "");
    w.loop->apply_reset();
    w.poses.open();
    w.started = true;
    w.wall0 = Clock::now();
    w.cpu0 = process_cpu_s();
    if (w.vision) w.vision->start();
    if (w.link) {
        w.loop->begin();
        return;
    }
    w.loop_thread = std::thread([&w] { w.run_loop(); });
}

void SimWorld::stop() {
    auto& w = *impl_;
    const bool was_running = running();
    w.stop_req.store(true);
    if (w.loop_thread.joinable()) w.loop_thread.join();
    else if (w.link && was_running) w.loop->publish_stats();
    if (w.vision) w.vision->join();  // the frames already queued are still processed
    w.poses.close();
}

bool SimWorld::running() const {
    const bool on = impl_->link ? impl_->started : impl_->loop_thread.joinable();
    return on && !impl_->stop_req.load();
}

link::LinkDriver* SimWorld::link_driver() { return impl_->link.get(); }

std::string SimWorld::error() const { return impl_->error.get(); }

std::string SimWorld::port_path() const { return impl_->faults.port_path(); }
std::vector<link::PortInfo> SimWorld::ports() const { return impl_->faults.ports(); }
vision::PoseStream& SimWorld::poses() { return impl_->poses; }
double SimWorld::time_s() const { return impl_->clock.now_s(); }

bool SimWorld::wait_until(double t_s, double wall_timeout_s) const {
    if (impl_->link) {
        if (!running()) return impl_->clock.now_s() >= t_s;
        impl_->link->run_until(t_s, {});
        return impl_->clock.now_s() >= t_s;
    }
    const auto t0 = Clock::now();
    while (impl_->clock.now_s() < t_s) {
        if (!running() || seconds_since(t0) > wall_timeout_s) return false;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return true;
}

void SimWorld::reset_robot(double x_mm, double y_mm, double heading_rad, const std::string& reason) {
    impl_->experimenter.request(x_mm, y_mm, heading_rad, reason.empty() ? "reset_robot" : reason);
    if (!running()) impl_->loop->apply_reset();
}

std::vector<SimIntervention> SimWorld::take_interventions() { return impl_->experimenter.take_carries(); }

void SimWorld::swap_battery() {
    impl_->faults.request_swap();
    if (!running()) impl_->loop->apply_operator();
}

bool SimWorld::camera_failed() const { return impl_->poses.failed(); }
bool SimWorld::reopen_camera() { return impl_->poses.reopen(); }

twin::LedPose SimWorld::led_truth() const { return impl_->report.led(); }

void SimWorld::on_frame(std::function<void(const FrameRecord&)> cb) {
    if (running()) throw std::logic_error("SimWorld::on_frame: set it before start()");
    if (impl_->vision) impl_->vision->on_frame(std::move(cb));
}

SimStats SimWorld::stats() const {
    const auto& w = *impl_;
    SimStats s = sim_stats(w.report.stats(), w.vision ? w.vision->counts() : VisionCounts{}, w.poses.dropped(),
                           w.poses.reopen_times(), w.clock.now_s(), w.started ? seconds_since(w.wall0) : 0);
    if (w.link) s.link_s = w.link->link_s();
    if (w.started) s.cpu_s = process_cpu_s() - w.cpu0;
    return s;
}

twin::Twin& SimWorld::twin() { return *impl_->twin; }
emu::EmulatedBoard& SimWorld::board() { return *impl_->board; }

}  // namespace gl::simworld
