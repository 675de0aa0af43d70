// The experimenter of the sim world: carries the robot back to a pose, on request
// (SimWorld::reset_robot) or on its own (auto_recenter: while no trial runs, a fallen robot or
// one whose LED is within recenter_margin_mm of the arena border goes back to the start pose;
// with recenter_every_trial also after every trial). The check runs right after a TRIAL_DONE,
// so a trial's track is never cut. A reset holds the pulses the firmware commands (the standing
// centre pulses on a limp channel) and settles the twin for settle_s; board time does not move.
//
// Every carry with a reason is a human intervention on a real arena: it is logged (board time,
// reason, where the robot was, where it went) until the host takes the log (take_carries()), so
// the session counts and journals each one. The placement at start() has no reason and is not
// logged: it is the set-up, as a person puts the robot down before a session.
//
// Threads: request() and take_carries() from any thread; check() and apply_pending() from the
// loop thread, or from the owner while the loop thread is not running (start(), reset_robot() on
// a stopped world). The pending request and the carry log are guarded by m_; the twin, the board
// and trial_seen_ are the loop thread's.
#pragma once
#include <mutex>
#include <string>
#include <vector>

#include "simworld/sim_stats.h"
#include "simworld/sim_world.h"
#include "vision/arena_spec.h"

namespace gl::simworld {

class Experimenter {
public:
    Experimenter(const SimWorldOptions& options, const vision::ArenaSpec& arena, emu::EmulatedBoard& board,
                 twin::Twin& twin);

    // Asks for the robot at (x, y, heading) before the loop's next step (replaces a pending
    // request). A non-empty reason makes the carry a logged intervention.
    void request(double x_mm, double y_mm, double heading_rad, const std::string& reason);
    // Carries out a pending request (stats.resets counts it); false when there was none.
    bool apply_pending(LoopStats& stats);
    // The logged carries since the last call, oldest first.
    std::vector<SimIntervention> take_carries();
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
    std::string reason_;  // of the pending request
    std::vector<SimIntervention> carries_;
};

}  // namespace gl::simworld
