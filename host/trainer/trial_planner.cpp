#include "trainer/trial_planner.h"
#include <algorithm>
#include <cmath>

namespace gl::trainer {

bool HomingTarget::contains(double x, double y) const {
    return std::abs(x - x_mm) <= tol_x_mm && std::abs(y - y_mm) <= tol_y_mm;
}

double room_mm(const BoundaryGuard& guard, double x_mm, double y_mm, double angle_rad) {
    const double lo_x = guard.margin_mm, hi_x = guard.arena.length_mm - guard.margin_mm;
    const double lo_y = guard.margin_mm, hi_y = guard.arena.width_mm - guard.margin_mm;
    // A robot a little inside the margin (a trial the guard stopped, a homing walk that ended
    // there) counts from the margin's edge: the guard lets it walk inwards (boundary_guard.h).
    x_mm = std::clamp(x_mm, lo_x, hi_x);
    y_mm = std::clamp(y_mm, lo_y, hi_y);
    const double c = std::cos(angle_rad), s = std::sin(angle_rad);
    double t = INFINITY;
    if (c > 1e-12) t = std::min(t, (hi_x - x_mm) / c);
    if (c < -1e-12) t = std::min(t, (lo_x - x_mm) / c);
    if (s > 1e-12) t = std::min(t, (hi_y - y_mm) / s);
    if (s < -1e-12) t = std::min(t, (lo_y - y_mm) / s);
    return t;
}

double expected_distance_mm(const Genes& g, int cycles, const std::vector<double>& scored_d_mm,
                            const PlannerConfig& cfg) {
    if (!scored_d_mm.empty()) return cfg.score_margin * *std::max_element(scored_d_mm.begin(), scored_d_mm.end());
    return cfg.stride_factor * cycles * g.L_mm();
}

TrialPlan plan_trial(const BoundaryGuard& guard, const RobotPose& pose, double expected_mm, int preferred_direction,
                     const PlannerConfig& cfg, const PathBend& bend) {
    TrialPlan p;
    p.need_mm = expected_mm + cfg.slack_mm;
    p.direction = preferred_direction < 0 ? -1 : 1;
    if (!pose.heading_known) {
        p.kind = TrialPlan::Kind::probe;
        return p;
    }
    p.room_forward_mm = room_mm(guard, pose.x_mm, pose.y_mm, pose.heading_rad + bend.forward_rad);
    p.room_backward_mm = room_mm(guard, pose.x_mm, pose.y_mm, pose.heading_rad + M_PI + bend.backward_rad);
    const double room_pref = p.direction > 0 ? p.room_forward_mm : p.room_backward_mm;
    const double room_other = p.direction > 0 ? p.room_backward_mm : p.room_forward_mm;
    if (room_pref >= p.need_mm) {
        p.kind = TrialPlan::Kind::go;
        return p;
    }
    if (room_other >= p.need_mm) {
        p.kind = TrialPlan::Kind::go;
        p.direction = -p.direction;
        return p;
    }
    p.kind = TrialPlan::Kind::home;
    if (!cfg.can_steer) {
        // Slide along the heading's line to the end opposite the trial's travel, so the trial
        // gets the line's whole length less the zone's tolerance; of the two directions, the
        // one that needs the shorter walk there.
        const double inset = cfg.zone_tol_x_mm + 20;
        const bool forward = p.room_backward_mm <= p.room_forward_mm;
        const double back = std::max(0.0, (forward ? p.room_backward_mm : p.room_forward_mm) - inset);
        const double travel =
            forward ? pose.heading_rad + bend.forward_rad : pose.heading_rad + M_PI + bend.backward_rad;
        p.direction = forward ? 1 : -1;
        p.target.x_mm = pose.x_mm - back * std::cos(travel);
        p.target.y_mm = pose.y_mm - back * std::sin(travel);
        p.target.tol_x_mm = p.target.tol_y_mm = cfg.zone_tol_x_mm;
        p.target.heading_rad = pose.heading_rad;
        p.target.heading_tol_rad = M_PI;
        return p;
    }
    // Home: face along x (the nearer of +x and -x), stand near one short side.
    const double axis = std::cos(pose.heading_rad) >= 0 ? 0.0 : M_PI;
    const double usable = guard.arena.length_mm - 2 * guard.margin_mm;
    // The zone's centre: far enough from its side for the zone's tolerance, and no further in
    // than the trial's need allows (a short trial can start nearer the middle).
    const double inset = std::min(cfg.zone_tol_x_mm + 5, std::max(0.0, usable - p.need_mm));
    const double west_x = guard.margin_mm + inset + cfg.zone_tol_x_mm;
    const double east_x = guard.arena.length_mm - west_x;
    const bool go_west = std::abs(pose.x_mm - west_x) <= std::abs(pose.x_mm - east_x);
    p.target.x_mm = go_west ? west_x : east_x;
    p.target.y_mm = guard.arena.width_mm / 2;
    p.target.tol_x_mm = cfg.zone_tol_x_mm;
    p.target.tol_y_mm = cfg.zone_tol_y_mm;
    p.target.heading_tol_rad = cfg.heading_tol_rad;
    // From the west zone the trial goes towards +x: forward when facing +x.
    const int travel_x = go_west ? 1 : -1;
    const int facing_x = axis == 0.0 ? 1 : -1;
    p.direction = travel_x * facing_x;
    // Facing so that the trial's chord, not its start heading, runs along x.
    p.target.heading_rad = axis - (p.direction > 0 ? bend.forward_rad : bend.backward_rad);
    return p;
}

}  // namespace gl::trainer
