// The fault injector of the sim world (SimWorldOptions::faults, sim_faults.h): at the moments
// the fault plan gives, it acts on the parts the way the fault acts on hardware: the board resets
// or loses its supply, the pty is closed and a new one appears, the twin's servo jams or its body
// is pushed, the camera stops or fails; every physics step it checks the pack for a brown-out
// (board_on_pack); and it carries out the operator's battery swaps. The line noise is set up
// with the board (the UART's byte faults), the battery with the twin (TwinOptions.battery).
//
// Threads: after_step() and apply_requests() on the loop thread (or the owner while the loop
// thread is not running), which owns the board, the twin and the transport. request_swap()
// (an atomic counter), port_path() and ports() (the published port, under m_) from any thread.
// camera_blind() on the loop thread.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "link/port_list.h"
#include "simworld/host_guard.h"
#include "simworld/pose_queue.h"
#include "simworld/sim_faults.h"
#include "simworld/sim_stats.h"
#include "simworld/sim_world.h"

namespace gl::emu {
class EmulatedBoard;
class PseudoTerminal;
}  // namespace gl::emu

namespace gl::simworld {

// The moments of one fault: the given times, and a Poisson process at the given rate.
class FaultTimer {
public:
    FaultTimer(const FaultTimes& times, uint64_t seed);  // throws on a negative time or rate
    // True once for every moment at or before t_s not yet reported (call until it says false).
    bool due(double t_s);

private:
    std::vector<double> at_;  // sorted
    size_t next_at_ = 0;
    double rate_per_s_ = 0;
    double next_random_ = 0;
    std::mt19937_64 rng_;
};

// An Uno-like serial number from the seed: 20 upper-case hex digits.
std::string sim_usb_serial(uint64_t seed);

class FaultInjector {
public:
    FaultInjector(const SimWorldOptions& options, emu::EmulatedBoard& board, twin::Twin& twin,
                  CountingTransport& transport, PoseQueue& poses);
    ~FaultInjector();

    // After the physics step that ended at board time t_s: the faults due, the brown-out check,
    // the operator's requests.
    void after_step(double t_s, LoopStats& stats);
    void apply_requests(double t_s, LoopStats& stats);
    // The camera gives no frame at t_s (stopped, or the capture failed).
    bool camera_blind(double t_s) const;

    void request_swap() { swap_requests_.fetch_add(1); }
    std::string port_path() const;
    std::vector<link::PortInfo> ports() const;

private:
    static void record(LoopStats& stats, FaultKind kind, double t_s, double value);
    void unplug(double t_s, LoopStats& stats);
    void plug(double t_s, LoopStats& stats);
    void check_supply(double t_s, LoopStats& stats);
    void publish_port(const std::string& path);

    const SimWorldOptions& opt_;
    const SimFaultOptions& f_;
    emu::EmulatedBoard& board_;
    twin::Twin& twin_;
    CountingTransport& transport_;
    PoseQueue& poses_;
    FaultTimer camera_stop_, camera_gone_, board_reset_, replug_, jam_, push_;
    std::atomic<int> swap_requests_{0};
    // Loop thread.
    double blind_until_ = -1;  // camera stopped until this board time
    WirePort spare_;           // the next port, made while the old one existed
    unsigned plugs_ = 0;       // wires made (lock-step mode names them by it)
    double plug_at_ = -1;      // unplugged: the new port appears then
    bool browned_ = false;     // the pack is below the brown-out level
    double unjam_at_ = -1;
    // Any thread.
    mutable std::mutex m_;
    std::string port_;  // empty while unplugged
    const std::string serial_;
};

}  // namespace gl::simworld
