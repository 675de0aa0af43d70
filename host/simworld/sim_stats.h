// The sim world's statistics and what the loop thread shows the other threads.
//
// LoopStats: the loop thread's own counters (where its wall time went, the guard, the
// experimenter's resets), kept without a lock by that thread (or by the owner while the loop
// thread is not running: start(), reset_robot() on a stopped world).
// LoopReport: what the loop publishes for the other threads: a copy of its counters (every 64
// steps and when it ends) and the twin's LED pose (at every camera frame, every 16 steps
// without camera, after every reset). Written by the loop thread (or the owner while it is not
// running), read by any thread; its one mutex m_ guards both.
// VisionCounts: the vision pipeline's frame counts, kept under the pipeline's lock.
// sim_stats(): SimWorld::stats(), the published counters put together with the vision's frame
// counts and the pose queue's drops and camera reopens.
#pragma once
#include <cstdint>
#include <mutex>
#include <vector>

#include "simworld/sim_world.h"
#include "twin/twin.h"

namespace gl::simworld {

struct LoopStats {
    uint64_t physics_steps = 0;
    double board_s = 0, physics_s = 0, vision_inline_s = 0, vision_wait_s = 0, guard_wait_s = 0, pace_wait_s = 0;
    uint64_t guard_waits = 0, guard_timeouts = 0, host_bytes = 0, resets = 0, recenters = 0;
    bool fallen = false;
    // The fault injector's (SimStats has their meaning).
    uint64_t battery_swaps = 0, brownouts = 0, board_resets = 0, unplugs = 0, replugs = 0, camera_stops = 0,
             camera_gone = 0, jams = 0, pushes = 0;
    uint64_t to_board_dropped = 0, to_board_corrupted = 0, to_host_dropped = 0, to_host_corrupted = 0;
    std::vector<FaultEvent> faults;
    double battery_soc = 1, battery_used_mah = 0, battery_v = 0, bus_v = 0;
};

struct VisionCounts {
    uint64_t frames = 0, valid_samples = 0;
    double render_s = 0, track_s = 0;  // wall time, summed over the frames
};

class LoopReport {
public:
    void publish_stats(const LoopStats& s);
    void publish_led(const twin::LedPose& p);
    LoopStats stats() const;
    twin::LedPose led() const;

private:
    mutable std::mutex m_;
    LoopStats stats_;
    twin::LedPose led_{};
};

// sim_time_s: board time; wall_s: wall time since start() (0 before).
SimStats sim_stats(const LoopStats& loop, const VisionCounts& vision, uint64_t dropped_poses,
                   const std::vector<double>& camera_reopens, double sim_time_s, double wall_s);

}  // namespace gl::simworld
