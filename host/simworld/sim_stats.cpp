#include "simworld/sim_stats.h"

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

SimStats sim_stats(const LoopStats& l, const VisionCounts& v, uint64_t dropped_poses, double sim_time_s,
                   double wall_s) {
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
    s.dropped_poses = dropped_poses;
    return s;
}

}  // namespace gl::simworld
