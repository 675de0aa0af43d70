#include "trainer/homing.h"
#include <algorithm>
#include <cmath>
#include <sstream>
#include "trainer/plain_number.h"

namespace gl::trainer {
namespace {

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }
// The angle that turns `heading` onto the axis `axis` either way round, in [-pi/2, pi/2].
double axis_error(double axis, double heading) { return std::remainder(axis - heading, M_PI); }
double deg(double rad) { return rad * 180 / M_PI; }

HomingStep turn_step(double by_rad, const HomingParams& p) {
    HomingStep s;
    s.kind = HomingStep::Kind::turn;
    // Left side backwards, right side forwards: a turn to the left (counter-clockwise, +angle).
    s.left_pct = by_rad > 0 ? -100 : 100;
    s.right_pct = -s.left_pct;
    const double rate = std::max(p.turn_rad_per_cycle, 1e-3);
    if (std::abs(by_rad) < rate) {
        // Less than one cycle's turn: one cycle with the strides scaled down to it (the turn
        // rate goes with the stride scale), no less than min_turn_pct.
        const double pct = std::clamp(100 * std::abs(by_rad) / rate, p.min_turn_pct, 100.0);
        s.left_pct = std::copysign(pct, s.left_pct);
        s.right_pct = -s.left_pct;
        s.cycles = 1;
        s.expected_turn_rad = std::copysign(rate * pct / 100, by_rad);
        return s;
    }
    s.cycles = std::clamp(static_cast<int>(std::lround(std::abs(by_rad) / rate)), 1, p.max_cycles_per_leg);
    s.expected_turn_rad = std::copysign(std::min(std::abs(by_rad), s.cycles * rate), by_rad);
    return s;
}

}  // namespace

HomingStep next_homing_step(const RobotPose& pose, const HomingTarget& target, const HomingParams& p) {
    const double dx = target.x_mm - pose.x_mm, dy = target.y_mm - pose.y_mm;
    const double dist = std::hypot(dx, dy);
    const double bearing = wrap_pi(std::atan2(dy, dx) - pose.heading_rad);  // of the target, from the heading
    HomingStep s;
    if (!p.can_steer) {
        // Only along the heading: the along-axis offset is all it can correct.
        const double along = dist * std::cos(bearing);
        if (std::abs(along) <= target.tol_x_mm) return s;  // arrived
        s.kind = HomingStep::Kind::walk;
        s.direction = along > 0 ? 1 : -1;
        const double stride = std::max(p.stride_mm_per_cycle, 1.0);
        s.cycles = std::clamp(static_cast<int>(std::ceil(std::abs(along) / stride)), 1, p.max_cycles_per_leg);
        return s;
    }
    if (target.contains(pose.x_mm, pose.y_mm)) {
        const double err = target.any_end ? axis_error(target.heading_rad, pose.heading_rad)
                                          : wrap_pi(target.heading_rad - pose.heading_rad);
        if (std::abs(err) <= target.heading_tol_rad) return s;  // arrived
        return turn_step(err, p);
    }
    const bool forward = std::abs(bearing) <= p.walk_cone_rad;
    const bool backward = std::abs(bearing) >= M_PI - p.walk_cone_rad;
    if (!forward && !backward) return turn_step(std::remainder(bearing, M_PI), p);
    s.kind = HomingStep::Kind::walk;
    s.direction = forward ? 1 : -1;
    // The bearing error of the travel direction (+: the target is to the left of it). Walking
    // forwards, a longer right stride turns left; walking backwards the same stride difference
    // turns the body the other way, so the difference changes sign.
    const double err = forward ? bearing : wrap_pi(bearing - M_PI);
    const double diff = std::clamp(p.steer_gain * deg(err), -60.0, 60.0) * (forward ? 1 : -1);
    s.left_pct = diff > 0 ? 100 - diff : 100;
    s.right_pct = diff < 0 ? 100 + diff : 100;
    const double stride = std::max(p.stride_mm_per_cycle, 1.0);
    s.cycles = std::clamp(static_cast<int>(std::ceil(dist / stride)), 1, p.max_cycles_per_leg);
    return s;
}

std::string HomingResult::detail_json() const {
    std::ostringstream o;
    o << "{\"success\":" << (success ? "true" : "false") << ",\"time_s\":" << plain_number(time_s)
      << ",\"energy_mj\":" << plain_number(energy_mj) << ",\"distance_mm\":" << plain_number(distance_mm)
      << ",\"legs\":" << legs << ",\"start\":[" << plain_number(start_x_mm) << "," << plain_number(start_y_mm)
      << "],\"end\":[" << plain_number(end_x_mm) << "," << plain_number(end_y_mm) << "]";
    if (end.heading_known) o << ",\"heading_deg\":" << plain_number(deg(end.heading_rad), 4);
    o << "}";
    return o.str();
}

HomingWalk::HomingWalk(TrialRobot& robot, vision::PoseStream& poses, const Genes& gait, HomingParams params,
                       HomingBudget budget, std::function<void(double, double)> steer)
    : robot_(robot), poses_(poses), gait_(gait), params_(params), budget_(budget), steer_(std::move(steer)) {
    if (!steer_) params_.can_steer = false;
}

RobotPose HomingWalk::locate(double timeout_s) {
    poses_.flush();
    vision::PoseSample s;
    // A few frames may be lost in a row; the robot stands still, any valid one will do.
    for (int i = 0; i < 30; ++i) {
        if (!poses_.next(s, timeout_s)) break;
        if (s.valid) {
            RobotPose p;
            p.x_mm = s.x_mm;
            p.y_mm = s.y_mm;
            return p;
        }
    }
    throw TrialFailure("homing: no valid pose sample from the camera");
}

RobotPose HomingWalk::leg(const RobotPose& before, const HomingStep& step, HomingResult& r) {
    return leg(before, step, r, gait_, true);
}

RobotPose HomingWalk::leg(const RobotPose& before, const HomingStep& step, HomingResult& r, const Genes& gait,
                          bool learn) {
    if (steer_) steer_(step.left_pct, step.right_pct);
    robot_.label(TrialLabel{0, 0, 0, 0, step.direction});
    // Half a second, the trial's settle: at 0.2 s the body is still moving from the last walk,
    // and the pose located below would bend the leg's chord (and the heading taken from it).
    robot_.hold_start_pose(0.5);
    robot_.set_gait(gait);
    const RobotPose p0 = locate();
    robot_.start_trial(step.cycles, step.direction);
    TrialOutcome out = robot_.wait_trial_done(step.cycles * gait.T_ms() / 1000.0 + 5.0);
    if (!out.failure.empty()) throw TrialFailure(out.failure);
    RobotPose p1 = locate();
    r.legs += 1;
    r.time_s += out.duration_s;
    r.energy_mj += out.energy_mj;
    const double moved = std::hypot(p1.x_mm - p0.x_mm, p1.y_mm - p0.y_mm);
    r.distance_mm += moved;
    p1.heading_known = before.heading_known;
    p1.heading_rad = before.heading_rad;
    if (!learn) {
        if (on_leg_) on_leg_(step, before, p1);
        return p1;
    }
    if (step.kind == HomingStep::Kind::turn) {
        p1.heading_rad = wrap_pi(before.heading_rad + step.expected_turn_rad);
        // In cycles of a full-stride turn (a scaled-down one turns proportionally less).
        turn_cycles_since_ += std::copysign(step.cycles * std::abs(step.left_pct) / 100, step.expected_turn_rad);
    } else if (moved >= budget_.heading_mm) {
        const double chord = std::atan2(p1.y_mm - p0.y_mm, p1.x_mm - p0.x_mm);
        p1.heading_rad = wrap_pi(step.direction > 0 ? chord : chord + M_PI);
        p1.heading_known = true;
        if (measured_ && std::abs(turn_cycles_since_) >= 0.5) {
            // The turn that really happened since the last measured heading, per commanded cycle.
            const double rate = wrap_pi(p1.heading_rad - measured_heading_) / turn_cycles_since_;
            if (rate > 0.02 && rate < 1.5) params_.turn_rad_per_cycle = 0.5 * params_.turn_rad_per_cycle + 0.5 * rate;
        }
        measured_ = true;
        measured_heading_ = p1.heading_rad;
        turn_cycles_since_ = 0;
        // The stride of this walk (a straight one says the most), smoothed.
        if (step.left_pct == step.right_pct)
            params_.stride_mm_per_cycle = 0.5 * params_.stride_mm_per_cycle + 0.5 * moved / step.cycles;
    }
    if (on_leg_) on_leg_(step, before, p1);
    return p1;
}

TravelMeasurement HomingWalk::gait_probe(RobotPose& pose, HomingResult& r, const Genes& gait, int cycles,
                                         int direction) {
    HomingStep s;
    s.kind = HomingStep::Kind::walk;
    s.direction = direction < 0 ? -1 : 1;
    s.cycles = cycles;
    const RobotPose before = pose;
    if (steer_) steer_(100, 100);
    RobotPose after = leg(before, s, r, gait, false);
    // The walk said nothing about the homing gait's heading: the robot may have turned.
    after.heading_known = false;
    TravelMeasurement m;
    const double dx = after.x_mm - before.x_mm, dy = after.y_mm - before.y_mm;
    m.cycles = cycles;
    m.stride_mm = std::hypot(dx, dy) / cycles;
    m.ok = std::hypot(dx, dy) >= budget_.stuck_mm;
    if (m.ok) m.start_angle_rad = std::atan2(dy, dx);  // the chord: the caller corrects it for the turn
    pose = after;
    measured_ = false;
    return m;
}

void HomingWalk::probe(RobotPose& pose, HomingResult& r, int cycles) {
    HomingStep s;
    s.kind = HomingStep::Kind::walk;
    s.direction = cycles < 0 ? -1 : 1;
    s.cycles = std::abs(cycles);
    pose = leg(pose, s, r);
    if (!pose.heading_known)
        throw TrialFailure("homing: the probe walk moved the robot less than " + plain_number(budget_.heading_mm) +
                           " mm");
}

HomingResult HomingWalk::run(const RobotPose& start, const HomingTarget& target,
                             const std::function<bool(const RobotPose&)>& good_enough) {
    HomingResult r;
    r.start_x_mm = start.x_mm;
    r.start_y_mm = start.y_mm;
    RobotPose cur = start;
    // The start heading (from the last trial's track or walk) is a measured one.
    measured_ = start.heading_known;
    measured_heading_ = start.heading_rad;
    turn_cycles_since_ = 0;
    // How far the robot is from the zone's box (0 inside it).
    auto dist = [&](const RobotPose& p) {
        return std::hypot(std::max(0.0, std::abs(target.x_mm - p.x_mm) - target.tol_x_mm),
                          std::max(0.0, std::abs(target.y_mm - p.y_mm) - target.tol_y_mm));
    };
    double best = dist(cur);
    int no_progress = 0, stuck = 0;
    auto finish = [&](bool ok, std::string why) {
        r.success = ok;
        r.reason = std::move(why);
        r.end = cur;
        r.end_x_mm = cur.x_mm;
        r.end_y_mm = cur.y_mm;
        try {
            if (steer_) steer_(100, 100);
        } catch (const TrialFailure&) {
            // The link is gone: the trial that follows reports it (the firmware resets the
            // steering at the end of every trial anyway).
        }
        return r;
    };
    try {
        while (true) {
            HomingStep step = next_homing_step(cur, target, params_);
            const bool arrived = step.kind == HomingStep::Kind::arrived || (good_enough && good_enough(cur));
            const bool verify = arrived && params_.can_steer && turn_cycles_since_ != 0;
            if (arrived && !verify) return finish(true, "");
            if (r.legs >= budget_.max_legs)
                return finish(false, "budget: " + std::to_string(r.legs) + " legs without reaching the zone");
            if (r.time_s >= budget_.max_time_s)
                return finish(false,
                              "budget: " + plain_number(r.time_s, 3) + " s of walking without reaching the zone");
            if (r.energy_mj >= budget_.max_energy_mj)
                return finish(false, "budget: " + plain_number(r.energy_mj, 4) + " mJ spent without reaching the zone");
            if (verify) {
                // The heading after a turn is dead reckoning: one cycle towards the zone's centre
                // along it measures it (and the turn rate) before arriving.
                const double along = (target.x_mm - cur.x_mm) * std::cos(cur.heading_rad) +
                                     (target.y_mm - cur.y_mm) * std::sin(cur.heading_rad);
                step = HomingStep{};
                step.kind = HomingStep::Kind::walk;
                step.direction = along >= 0 ? 1 : -1;
                step.cycles = 1;
            }
            const RobotPose before = cur;
            cur = leg(cur, step, r);
            if (step.kind != HomingStep::Kind::walk || verify) continue;
            const double moved = std::hypot(cur.x_mm - before.x_mm, cur.y_mm - before.y_mm);
            stuck = moved < budget_.stuck_mm ? stuck + 1 : 0;
            if (stuck >= 2)
                return finish(false, "stuck: the LED moved " + plain_number(moved, 3) + " mm in " +
                                         std::to_string(step.cycles) + " cycles of walking");
            const double d = dist(cur);
            if (d < best - std::min(10.0, 0.2 * best) || d == 0) {
                best = d;
                no_progress = 0;
            } else if (++no_progress >= budget_.no_progress_legs) {
                return finish(false, "no progress: " + std::to_string(no_progress) + " walks without getting nearer (" +
                                         plain_number(d, 3) + " mm from the zone)");
            }
        }
    } catch (const TrialFailure& e) {
        robot_.stop();
        return finish(false, std::string("measurement: ") + e.what());
    }
}

}  // namespace gl::trainer
