// The sim world: `gaitlab train --robot sim --camera sim` as a real learning session.
//
//   host (gl::link::Client on port_path())  <-- pty, or the in-process wire in lock-step -->
//        EmulatedBoard (the real gl::Firmware)
//        servo pulses --> Twin (MuJoCo) --> current, bus voltage --> the board's INA219
//        Twin LED --> VirtualCamera --> ArenaTracker (the real vision pipeline) --> poses()
//
// Everything runs in one virtual time base, the board clock (seconds since start()). One
// physics step (the twin's timestep, 1 ms by default) per loop iteration:
//   board.advance_us(step) -> commanded pulses -> twin.set_servo_pulses -> twin.step ->
//   twin current / bus voltage -> the emulated INA219 (so the firmware's W is the twin's energy);
// every camera period a frame is rendered at the twin's LED and tracked; the PoseSample
// (t_s = virtual time of the frame) goes into the poses() queue. With `vision_thread` the
// render + track runs on a second thread, pipelined behind the physics (bounded queue, frames in
// order: the samples are the same as without the thread, for a given seed).
//
// Time, lock-step (SimWorldOptions::lockstep, what gaitlab train uses): no loop thread; the world
// steps only while the host waits (link_driver(), poses().next(), wait_until()), on the host's
// thread, so a seed gives the same session on a quiet or a loaded machine.
// Time, free-running: as fast as the CPU allows (realtime = false), with a host-silence guard: while no byte
// came from the host for `guard_ms` of board time, the loop waits (wall clock, up to
// `guard_wait_s`) for host traffic; if none comes it moves on by another guard_ms and waits
// again. So a live host that talks at least every guard_ms of wall time (use a short keepalive,
// e.g. 20 ms) never sees the 500 ms failsafe fire spuriously, and a dead host still triggers it
// (the board then crawls at guard_ms / guard_wait_s of real time until the host is back).
// realtime = true paces board time to the wall clock instead.
//
// The parts are one file each (listed in sim_world.cpp), each with the threads that touch it
// and its lock documented there; docs/simworld.md has the table.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "link/link_driver.h"
#include "link/port_list.h"
#include "simworld/frame_delivery.h"
#include "simworld/sim_faults.h"
#include "twin/twin.h"
#include "twin/twin_options.h"
#include "vision/pose_stream.h"

namespace gl::emu {
class EmulatedBoard;
}

namespace gl::simworld {

struct SimCameraOptions {
    bool enabled = true;  // false: no frames at all (poses() never yields a sample)
    // The vision defaults' 640x480 camera scaled to this size (K scaled). 320x240 tracks the
    // twin's LED within ~0.5 mm (640x480: ~0.15 mm) at a quarter of the render + track cost.
    int width = 320;
    int height = 240;
    double fps = 30;
    double noise_sigma = 2.0;  // grey levels (VirtualCameraConfig default)
    bool distortion = true;    // the default barrel distortion (false: an ideal lens)
    double dropout_probability = 0;
    // The LED's look drawn per session from the seed (vision::random_led_look), so the
    // trainer never depends on one appearance: sigma 1-3 px at 640x480 (scaled with the size),
    // peak 80-600 grey levels (a clipped core above ~180), blooming in half the sessions,
    // exposure 0-10 ms (motion blur). false: the virtual camera's default small LED.
    bool random_led_look = true;
    // The sensor noise of each frame: a run of a pool of noise_pool_frames + 1 frames' worth of
    // Gaussian noise drawn once, at an offset from the seed (VirtualCameraConfig::
    // noise_pool_frames: the same per-pixel statistics at ~1/10 of the render cost). 0: fresh
    // noise per frame (cv::randn); then noise_ahead draws it on a worker thread while the physics
    // runs, when the vision is inline (lock-step).
    int noise_pool_frames = 32;
    bool noise_ahead = false;
    // When frames reach the host (frame_delivery.h). Default: at exposure. A webcam's 50-150 ms
    // with jitter: latency_s < 0 (drawn from the seed) and jitter_s 0.008.
    FrameDeliveryOptions delivery;
};

struct SimWorldOptions {
    RobotConfig robot = default_robot_config();  // the twin's geometry and servo calibrations
                                                 // (the firmware uses its EEPROM, defaults alike)
    std::string arena_file;                      // empty: <source>/config/arena.toml, else the built-in default arena
    std::string eeprom_path;                     // empty: the board's EEPROM in memory
    double payload_g = 0;
    twin::TwinOptions twin;     // robot, payload, seed, walls and timestep are set from the fields here
    bool walls = true;          // arena walls in the twin's world (twin::ArenaWalls)
    double timestep_s = 0.002;  // physics step (the twin's MuJoCo timestep; twin default 1 ms, its
                                // tests also pass at 2 ms, which doubles the speed; docs/simworld.md)
    SimCameraOptions camera;
    double start_x_mm = 300, start_y_mm = 200, start_heading_rad = 0;  // arena centre, facing +x
    double settle_s = 0.5;  // standing settle of the twin at start() (no board time passes)
    // The experimenter: while no trial runs, a robot that has fallen or whose LED is within
    // recenter_margin_mm of the arena border is carried back to the start pose (reset_robot()).
    // It happens right after a TRIAL_DONE, so a trial's track is never cut.
    // The margin is larger than half the robot's length (~110 mm at the LED), so a robot
    // stopped by a wall counts as near. recenter_every_trial: every TRIAL_DONE (spec §6's fixed
    // start pose) instead of only near the border.
    // Off by default: the host session keeps the robot in the arena itself; on for comparisons
    // (gaitlab train --experimenter). Every carry is logged (take_interventions()).
    bool auto_recenter = false;
    double recenter_margin_mm = 150;
    bool recenter_every_trial = false;
    bool realtime = false;
    // Lock-step: no loop thread and no pty. The world advances only while the host waits, on
    // the host's thread: the host's link client drives it through link_driver() (its timeouts
    // in virtual time), and poses().next() and wait_until() run it too. The board's port is an
    // in-process wire at the line rate (port_path() names it for the driver); the host-silence
    // guard is off (a host cannot fall behind a world that waits for it) and the vision runs
    // inline. A session is then the same for a seed on a quiet or a loaded machine.
    // Not with realtime.
    bool lockstep = false;
    unsigned seed = 1;      // camera noise, INA219 noise, twin variation
    double guard_ms = 300;  // host-silence guard (0 = off)
    double guard_wait_s = 1.0;
    bool vision_thread = true;       // render + track on a second thread
    std::string pty_symlink;         // optional symlink to the pty slave
    uint32_t baud = 115200;          // emulated line rate (0 = ideal wire)
    size_t max_queued_poses = 4096;  // oldest samples are dropped beyond this (a host not reading)
    SimFaultOptions faults;          // none by default (sim_faults.h)
    // How the board's port lists (ports()): an Arduino Uno's USB VID/PID, and a serial number
    // (empty: 20 hex digits from the seed, like an Uno's).
    int usb_vid = 0x2341, usb_pid = 0x0043;
    std::string usb_serial;
};

// One carry of the robot by the sim world's experimenter (auto recenter, reset_robot() with a
// reason): on a real arena, a person picking the robot up. Board time; LED pose before and after.
struct SimIntervention {
    double t_s = 0;
    std::string reason;
    double from_x_mm = 0, from_y_mm = 0, from_heading_rad = 0;
    double to_x_mm = 0, to_y_mm = 0, to_heading_rad = 0;
};

// One camera frame: what the tracker reported and where the twin's LED really was.
struct FrameRecord {
    double t_s = 0;
    vision::PoseSample sample;
    double truth_x_mm = 0, truth_y_mm = 0;  // twin LED projected on the floor, arena frame
};

struct SimStats {
    double sim_time_s = 0;  // board time since start()
    double wall_s = 0;      // wall time since start()
    double speedup = 0;     // sim_time_s / wall_s
    uint64_t physics_steps = 0;
    double steps_per_s = 0;  // physics steps per wall second
    uint64_t frames = 0;     // frames rendered and tracked
    uint64_t valid_samples = 0;
    double frames_per_s = 0;  // per wall second
    double render_ms = 0;     // per frame (mean)
    double track_ms = 0;      // per frame (mean)
    double render_s = 0;      // render, summed over the frames (wall; vision inline: on the loop's thread)
    double track_s = 0;       // track, summed over the frames
    // Where the loop thread's wall time went (seconds).
    double board_s = 0;           // emulated firmware + UART/pty
    double physics_s = 0;         // twin.step
    double vision_inline_s = 0;   // render + track on the loop thread (vision_thread = false)
    double vision_wait_s = 0;     // loop waiting for the vision thread (pipeline full)
    double guard_wait_s = 0;      // loop waiting for the host (silence guard)
    double pace_wait_s = 0;       // realtime pacing
    double link_s = 0;            // lock-step: the host's link work inside its waits (bytes to the
                                  // client, its keepalive, the wait conditions), between the steps
    double cpu_s = 0;             // CPU time of the whole process (every thread) since start()
    uint64_t guard_waits = 0;     // times the guard waited
    uint64_t guard_timeouts = 0;  // ... and the host stayed silent for guard_wait_s
    uint64_t host_bytes = 0;      // bytes the host sent
    uint64_t dropped_poses = 0;   // queue overflow
    uint64_t resets = 0;          // robot put back at a pose (reset_robot or auto recenter)
    uint64_t recenters = 0;       // ... of them by auto_recenter
    bool fallen = false;          // the twin's fallen() at the last check (every 64 steps)
    // Faults (SimWorldOptions::faults) and operator actions: how many, and each with its time.
    uint64_t battery_swaps = 0;
    uint64_t brownouts = 0;
    uint64_t board_resets = 0;  // scheduled resets (brown-outs and power cycles not included)
    uint64_t unplugs = 0, replugs = 0;
    uint64_t camera_stops = 0, camera_gone = 0, camera_reopens = 0;
    uint64_t jams = 0, pushes = 0;
    uint64_t to_board_dropped = 0, to_board_corrupted = 0;  // bytes, host -> board
    uint64_t to_host_dropped = 0, to_host_corrupted = 0;    // bytes, board -> host
    std::vector<FaultEvent> faults;                         // in board time order
    // The supply at the last publication (every 64 steps).
    double battery_soc = 1;       // 1 without a battery
    double battery_used_mah = 0;  // since the last swap
    double battery_v = 0;         // the pack's terminal voltage (the ideal supply's without one)
    double bus_v = 0;             // the INA219's bus voltage
};

class SimWorld {
public:
    explicit SimWorld(const SimWorldOptions& options);  // builds everything; throws on bad options
    ~SimWorld();                                        // stop()
    SimWorld(const SimWorld&) = delete;
    SimWorld& operator=(const SimWorld&) = delete;

    void start();  // places the robot at the start pose (standing, settled) and starts the loop
    void stop();   // stops and joins the threads; poses().next() then returns false
    bool running() const;
    // An exception thrown in the loop (e.g. a diverging simulation) stops the world; its text.
    std::string error() const;

    // pty slave path (lock-step: the wire's name): gl::link::ClientOptions::port. A replug fault
    // changes it; empty while the cable is out.
    std::string port_path() const;
    // Lock-step mode: gl::link::ClientOptions::driver for a client on port_path(); null otherwise.
    link::LinkDriver* link_driver();
    // The board's port as gl::link::list_ports() would list a real one (path, USB VID/PID,
    // serial number, board name): one entry, none while the cable is out. A host finds the
    // board again after a replug by VID/PID and serial number in this list.
    std::vector<link::PortInfo> ports() const;
    vision::PoseStream& poses();  // tracked LED positions, time base = time_s()
    double time_s() const;        // virtual (board) time since start()
    // Blocks until time_s() >= t_s (true) or the world stops / wall_timeout_s passes (false).
    // Note: while the host is silent, the guard throttles the clock; use this with the host
    // keepalive on, or expect the crawl. Lock-step: runs the world to t_s (no wall timeout).
    bool wait_until(double t_s, double wall_timeout_s = 60) const;

    // Puts the robot back at a pose (the experimenter carrying it back). Thread-safe: done by
    // the loop before its next step, holding the pulses the firmware commands (the standing
    // centre pulses while limp) and settling settle_s of twin time; board time does not move.
    // Every reset is logged as an intervention (take_interventions()) with the reason.
    void reset_robot(double x_mm, double y_mm, double heading_rad, const std::string& reason = "reset_robot");
    void reset_robot() { reset_robot(opt_.start_x_mm, opt_.start_y_mm, opt_.start_heading_rad); }
    // The carries (auto recenter and reset_robot) since the last call, oldest first: the channel
    // through which the host session counts and journals them.
    std::vector<SimIntervention> take_interventions();

    // The operator puts a fresh battery in (faults.battery). Thread-safe: done by the loop before
    // its next step, counted in SimStats::battery_swaps; with faults.board_on_pack the board
    // restarts (HELLO power_on).
    void swap_battery();
    // The camera (faults.camera_gone): true while the capture has failed; reopen_camera() is
    // the host reopening the device: true when the camera works again (at once when it never
    // failed), false while it is still gone. Thread-safe. Also poses().
    bool camera_failed() const;
    bool reopen_camera();

    // Ground truth of the last physics step (thread-safe snapshot).
    twin::LedPose led_truth() const;
    // Called on the vision side for every frame (loop or vision thread); set before start().
    void on_frame(std::function<void(const FrameRecord&)> cb);

    SimStats stats() const;
    const SimWorldOptions& options() const { return opt_; }
    // Direct access for tests and tools: only while the world is not running.
    twin::Twin& twin();
    emu::EmulatedBoard& board();

private:
    struct Impl;
    SimWorldOptions opt_;
    std::unique_ptr<Impl> impl_;
};

// The default arena file (GAITLAB_SOURCE_DIR/config/arena.toml) as built in.
std::string default_arena_file();

}  // namespace gl::simworld
