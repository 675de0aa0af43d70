// The experimenter of the sim world: carries the robot back to a pose, on request
// (SimWorld::reset_robot) or on its own (auto_recenter: while no trial runs, a fallen robot or
// one whose LED is within recenter_margin_mm of the arena border goes back to the start pose;
// with recenter_every_trial also after every trial). The check runs right after a TRIAL_DONE,
// so a trial's track is never cut. A reset holds the pulses the firmware commands (the standing
// centre pulses on a limp channel) and settles the twin for settle_s; board time does not move.
//
// Threads: request() from any thread; check() and apply_pending() from the loop thread, or from
// the owner while the loop thread is not running (start(), reset_robot() on a stopped world).
// The pending request is guarded by m_; the twin, the board and trial_seen_ are the loop
// thread's.
#pragma once
#include <mutex>

#include "simworld/sim_stats.h"
#include "simworld/sim_world.h"
#include "vision/arena_spec.h"

namespace gl::simworld {

class Experimenter {
public:
    Experimenter(const SimWorldOptions& options, const vision::ArenaSpec& arena, emu::EmulatedBoard& board,
                 twin::Twin& twin);

    // Asks for the robot at (x, y, heading) before the loop's next step (replaces a pending request).
    void request(double x_mm, double y_mm, double heading_rad);
    // Carries out a pending request (stats.resets counts it); false when there was none.
    bool apply_pending(LoopStats& stats);
    // Every 64 steps: records whether the twin has fallen (stats.fallen) and, with auto_recenter,
    // asks for the start pose when no trial runs and the robot has fallen, is near the border or
    // (recenter_every_trial) has just finished a trial (stats.recenters counts it).
    void check(LoopStats& stats);

private:
    struct Pose {
        double x_mm, y_mm, heading_rad;
    };

    const SimWorldOptions& opt_;
    const vision::ArenaSpec& arena_;
    emu::EmulatedBoard& board_;
    twin::Twin& twin_;
    bool trial_seen_ = false;  // a trial ran since the last check

    std::mutex m_;
    bool pending_ = false;
    Pose pose_{};
};

}  // namespace gl::simworld
