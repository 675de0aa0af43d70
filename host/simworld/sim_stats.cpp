#include "simworld/sim_stats.h"

#include <algorithm>

namespace gl::simworld {

void LoopReport::publish_stats(const LoopStats& s) {
    std::lock_guard l(m_);
    stats_ = s;
}

void LoopReport::publish_led(const twin::LedPose& p) {
    std::lock_guard l(m_);
    led_ = p;
}

LoopStats LoopReport::stats() const {
    std::lock_guard l(m_);
    return stats_;
}

twin::LedPose LoopReport::led() const {
    std::lock_guard l(m_);
    return led_;
}

SimStats sim_stats(const LoopStats& l, const VisionCounts& v, uint64_t dropped_poses,
                   const std::vector<double>& camera_reopens, double sim_time_s, double wall_s) {
    SimStats s;
    s.sim_time_s = sim_time_s;
    s.wall_s = wall_s;
    s.speedup = wall_s > 0 ? sim_time_s / wall_s : 0;
    s.physics_steps = l.physics_steps;
    s.steps_per_s = wall_s > 0 ? l.physics_steps / wall_s : 0;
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
    s.frames = v.frames;
    s.valid_samples = v.valid_samples;
    s.frames_per_s = wall_s > 0 ? v.frames / wall_s : 0;
    s.render_ms = v.frames ? 1000 * v.render_s / v.frames : 0;
    s.track_ms = v.frames ? 1000 * v.track_s / v.frames : 0;
    s.render_s = v.render_s;
    s.track_s = v.track_s;
    s.dropped_poses = dropped_poses;
    s.battery_swaps = l.battery_swaps;
    s.brownouts = l.brownouts;
    s.board_resets = l.board_resets;
    s.unplugs = l.unplugs;
    s.replugs = l.replugs;
    s.camera_stops = l.camera_stops;
    s.camera_gone = l.camera_gone;
    s.camera_reopens = camera_reopens.size();
    s.jams = l.jams;
    s.pushes = l.pushes;
    s.to_board_dropped = l.to_board_dropped;
    s.to_board_corrupted = l.to_board_corrupted;
    s.to_host_dropped = l.to_host_dropped;
    s.to_host_corrupted = l.to_host_corrupted;
    s.battery_soc = l.battery_soc;
    s.battery_used_mah = l.battery_used_mah;
    s.battery_v = l.battery_v;
    s.bus_v = l.bus_v;
    s.faults = l.faults;
    for (double t : camera_reopens) s.faults.push_back({FaultKind::camera_reopen, t, 0});
    std::stable_sort(s.faults.begin(), s.faults.end(),
                     [](const FaultEvent& a, const FaultEvent& b) { return a.t_s < b.t_s; });
    return s;
}

}  // namespace gl::simworld
