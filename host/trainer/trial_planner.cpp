#include "trainer/trial_planner.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace gl::trainer {
namespace {

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

TravelModel scaled(const TravelModel& m, const PlannerConfig& cfg) {
    TravelModel s = m;
    s.stride_mm *= cfg.score_margin;
    return s;
}

// The predicted positions, the end extended by the slack along the last step.
std::vector<PathPoint> padded_path(const TravelModel& m, double x, double y, double heading, int direction, int cycles,
                                   const PlannerConfig& cfg) {
    std::vector<PathPoint> p = predict_path(m, x, y, heading, direction, cycles);
    if (p.size() >= 2 && m.stride_mm > 0) {
        const PathPoint a = p[p.size() - 2], b = p.back();
        const double len = std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
        if (len > 1e-9)
            p.push_back(
                {b.x_mm + cfg.slack_mm * (b.x_mm - a.x_mm) / len, b.y_mm + cfg.slack_mm * (b.y_mm - a.y_mm) / len});
    }
    return p;
}

// How unsure a model is of its start bend (rad) and of its turn (rad per cycle).
double bend_uncertainty(const TravelModel& m, const PlannerConfig& cfg) {
    if (!m.from_trial) return cfg.probe_bend_sigma_rad;
    return std::max(m.bend_spread_rad, m.walks < 2 ? cfg.trial_bend_sigma_rad : 0.0);
}
double turn_uncertainty(const TravelModel& m, const PlannerConfig& cfg) {
    return m.from_trial ? cfg.trial_turn_sigma_rad : cfg.probe_turn_sigma_rad;
}

// The paths the trial may take: the model's, with the heading off by up to heading_tol and the
// turn by up to its uncertainty, either way (all from (x, y) and padded).
std::vector<std::vector<PathPoint>> possible_paths(const TravelModel& m, double x, double y, double heading,
                                                   int direction, int cycles, double heading_tol,
                                                   const PlannerConfig& cfg) {
    const double dw = turn_uncertainty(m, cfg);
    std::vector<std::vector<PathPoint>> out;
    for (double dh : {0.0, -heading_tol, heading_tol})
        for (double w : {0.0, -dw, dw}) {
            TravelModel v = scaled(m, cfg);
            v.turn_rad_per_cycle += w;
            out.push_back(padded_path(v, x, y, heading + dh, direction, cycles, cfg));
        }
    return out;
}

// How much room a predicted position keeps inside the guard's limits: the slack and the sway.
double clearance_mm(const TravelModel& m, const PlannerConfig& cfg) {
    return cfg.side_slack_mm + (m.sway_mm >= 0 ? m.sway_mm : cfg.default_sway_mm);
}
// How near the border a predicted position may come: the margin and the clearance.
double edge_mm(const BoundaryGuard& guard, const TravelModel& m, const PlannerConfig& cfg) {
    return guard.margin_mm + clearance_mm(m, cfg);
}

struct Candidate {
    bool valid = false;
    int direction = 1;
    HomingTarget target;
    // The smaller half-width of the start ranges (negative: none).
    double free_mm = -std::numeric_limits<double>::infinity();
    double cost = INFINITY;
};

}  // namespace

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

TravelModel nominal_travel(const Genes& g, const PlannerConfig& cfg) {
    TravelModel m;
    m.stride_mm = cfg.stride_factor * g.L_mm();
    return m;
}

bool path_fits(const BoundaryGuard& guard, const TravelModel& model, double x_mm, double y_mm, double heading_rad,
               int direction, int cycles, const PlannerConfig& cfg, double* free_mm) {
    // A robot that starts inside the margin of a side may walk out of it (the guard's start
    // allowance); every predicted position keeps the slack and the sway from the guard's limits.
    const GuardLimits limits = guard.limits(x_mm, y_mm);
    const double edge = clearance_mm(model, cfg);
    const double tol = cfg.heading_sigma_rad + bend_uncertainty(model, cfg);
    double worst = INFINITY;
    for (const auto& p : possible_paths(model, x_mm, y_mm, heading_rad, direction, cycles, tol, cfg))
        for (size_t k = 1; k < p.size(); ++k) worst = std::min(worst, limits.inside_mm(p[k].x_mm, p[k].y_mm) - edge);
    if (free_mm) *free_mm = worst;
    return worst >= 0;
}

TrialPlan plan_trial(const BoundaryGuard& guard, const RobotPose& pose, const TravelModel models[2], int cycles,
                     int preferred_direction, const PlannerConfig& cfg) {
    TrialPlan p;
    p.direction = preferred_direction < 0 ? -1 : 1;
    auto model = [&](int d) -> const TravelModel& { return models[d > 0 ? 0 : 1]; };
    if (!pose.heading_known) {
        p.kind = TrialPlan::Kind::probe;
        return p;
    }
    if (!model(1).known && !model(-1).known) {
        // Walk the gait a little from the middle, where it has room whichever way it goes.
        p.kind = TrialPlan::Kind::gait_probe;
        p.target.x_mm = guard.arena.length_mm / 2;
        p.target.y_mm = guard.arena.width_mm / 2;
        p.target.tol_x_mm = 60;
        p.target.tol_y_mm = 30;
        p.target.heading_tol_rad = M_PI;
        return p;
    }
    const int order[2] = {p.direction, -p.direction};
    for (int d : order) {
        const TravelModel& m = model(d);
        if (!m.known) continue;
        if (path_fits(guard, m, pose.x_mm, pose.y_mm, pose.heading_rad, d, cycles, cfg)) {
            p.kind = TrialPlan::Kind::go;
            p.direction = d;
            return p;
        }
    }
    p.kind = TrialPlan::Kind::home;

    if (!cfg.can_steer) {
        // Slide along the heading's line to the spot that leaves the predicted chord the most
        // room; of the directions with a model, the one with more.
        double best_room = -std::numeric_limits<double>::infinity();
        for (int d : order) {
            const TravelModel& m = model(d);
            if (!m.known) continue;
            const std::vector<PathPoint> path =
                padded_path(scaled(m, cfg), pose.x_mm, pose.y_mm, pose.heading_rad, d, cycles, cfg);
            const double chord = std::atan2(path.back().y_mm - pose.y_mm, path.back().x_mm - pose.x_mm);
            const double c = std::cos(chord - pose.heading_rad) >= 0 ? pose.heading_rad : pose.heading_rad + M_PI;
            const double inset = cfg.zone_tol_x_mm + 20;
            const double back = std::max(0.0, room_mm(guard, pose.x_mm, pose.y_mm, c + M_PI) - inset);
            const double room = room_mm(guard, pose.x_mm, pose.y_mm, c) + back;
            if (room <= best_room) continue;
            best_room = room;
            p.direction = d;
            p.fits = room >= cycles * m.stride_mm * cfg.score_margin + cfg.slack_mm;
            p.target.x_mm = pose.x_mm - back * std::cos(c);
            p.target.y_mm = pose.y_mm - back * std::sin(c);
            p.target.tol_x_mm = p.target.tol_y_mm = cfg.zone_tol_x_mm;
            p.target.heading_rad = pose.heading_rad;
            p.target.heading_tol_rad = M_PI;
        }
        return p;
    }

    Candidate best;
    for (int d : order) {
        const TravelModel& m = model(d);
        if (!m.known) continue;
        const double lo_x = edge_mm(guard, m, cfg), hi_x = guard.arena.length_mm - lo_x;
        const double lo_y = lo_x, hi_y = guard.arena.width_mm - lo_y;
        const double tol_needed = cfg.min_heading_tol_rad + cfg.heading_sigma_rad + bend_uncertainty(m, cfg);
        const auto paths = possible_paths(m, 0, 0, 0, d, cycles, tol_needed, cfg);
        const std::vector<PathPoint>& local = paths.front();  // the model's own path
        const double chord = std::atan2(local.back().y_mm, local.back().x_mm);
        double reach = 0;
        for (const PathPoint& q : local) reach = std::max(reach, std::hypot(q.x_mm, q.y_mm));
        for (double end : {0.0, M_PI}) {
            for (int t = -9; t <= 9; ++t) {
                const double tilt = cfg.max_tilt_rad * t / 9;
                const double rot = wrap_pi(end + tilt - chord);
                // The path's box, over the headings within the tolerance.
                double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
                for (const auto& path : paths)
                    for (const PathPoint& q : path) {
                        const double x = q.x_mm * std::cos(rot) - q.y_mm * std::sin(rot);
                        const double y = q.x_mm * std::sin(rot) + q.y_mm * std::cos(rot);
                        xmin = std::min(xmin, x);
                        xmax = std::max(xmax, x);
                        ymin = std::min(ymin, y);
                        ymax = std::max(ymax, y);
                    }
                // Where the spot's centre may be, so that every start in the spot keeps it inside.
                const double ax = lo_x + cfg.zone_tol_x_mm - xmin;
                const double bx = hi_x - cfg.zone_tol_x_mm - xmax;
                const double ay = lo_y + cfg.zone_tol_y_mm - ymin;
                const double by = hi_y - cfg.zone_tol_y_mm - ymax;
                Candidate c;
                c.valid = true;
                c.direction = d;
                c.free_mm = std::min(bx - ax, by - ay) / 2;
                // The spot nearest the robot within the middle half of where it may be (the
                // rest is kept for a heading tolerance a homing walk can meet).
                auto place = [](double v, double a, double b) {
                    if (b < a) return (a + b) / 2;
                    return std::clamp(v, a + (b - a) / 4, b - (b - a) / 4);
                };
                // ... and never outside the guard's rectangle (a path too long to fit at all).
                c.target.x_mm = std::clamp(place(pose.x_mm, ax, bx), guard.margin_mm + cfg.zone_tol_x_mm,
                                           guard.arena.length_mm - guard.margin_mm - cfg.zone_tol_x_mm);
                c.target.y_mm = std::clamp(place(pose.y_mm, ay, by), guard.margin_mm + cfg.zone_tol_y_mm,
                                           guard.arena.width_mm - guard.margin_mm - cfg.zone_tol_y_mm);
                c.target.tol_x_mm = cfg.zone_tol_x_mm;
                c.target.tol_y_mm = cfg.zone_tol_y_mm;
                c.target.heading_rad = rot;
                c.target.any_end = false;
                const double extra = c.free_mm > 0 && reach > 0 ? c.free_mm / 2 / reach : 0;
                c.target.heading_tol_rad = std::clamp(cfg.min_heading_tol_rad + extra, cfg.min_heading_tol_rad,
                                                      std::max(cfg.min_heading_tol_rad, cfg.heading_tol_rad));
                c.cost = std::hypot(c.target.x_mm - pose.x_mm, c.target.y_mm - pose.y_mm) +
                         60 * std::abs(wrap_pi(rot - pose.heading_rad)) + 40 * std::abs(tilt) +
                         (d != p.direction ? 20 : 0);
                const bool c_fits = c.free_mm >= 0, best_fits = best.free_mm >= 0;
                if (!best.valid || (c_fits && !best_fits) || (c_fits && best_fits && c.cost < best.cost) ||
                    (!c_fits && !best_fits && c.free_mm > best.free_mm))
                    best = c;
            }
        }
    }
    p.direction = best.direction;
    p.target = best.target;
    p.fits = best.free_mm >= 0;
    // No spot fits every path the gait may take (too long, or too unpredictable): the one
    // that leaves the most room, reached roughly (the guard ends the trial in time).
    if (!p.fits) p.target.heading_tol_rad = std::max(p.target.heading_tol_rad, cfg.heading_tol_rad);
    return p;
}

}  // namespace gl::trainer
