#include "trainer/arena_keeper.h"
#include <array>
#include <cmath>
#include <limits>
#include "trainer/plain_number.h"

namespace gl::trainer {
namespace {

const char* plan_name(TrialPlan::Kind k) {
    switch (k) {
    case TrialPlan::Kind::go: return "go";
    case TrialPlan::Kind::probe: return "probe";
    case TrialPlan::Kind::gait_probe: return "gait probe";
    case TrialPlan::Kind::home: return "home";
    }
    return "?";
}

}  // namespace

ArenaKeeper::ArenaKeeper(ArenaKeeperOptions opt, TrialRobot& robot, vision::PoseStream& poses, Journal& journal,
                         Assistance& assistance, std::function<void(double, double)> steer, ProgressReporter* progress)
    : opt_(opt),
      robot_(robot),
      journal_(journal),
      assistance_(assistance),
      progress_(progress),
      walk_(robot, poses, opt_.homing_gait, opt_.homing, opt_.budget, std::move(steer)) {
    opt_.planner.can_steer = walk_.params().can_steer;
}

void ArenaKeeper::say(const std::string& text) {
    if (progress_) progress_->message(text);
}

void ArenaKeeper::journal_interventions(int64_t trial_id) {
    for (const Intervention& i : assistance_.take_interventions()) {
        JournalEvent e;
        e.kind = "intervention";
        e.reason = i.reason;
        e.detail_json = i.detail_json;
        e.trial_id = trial_id;
        journal_.commit_event(e);
        ++counts_.interventions;
        pose_.heading_known = false;  // whoever carried it put it down facing some way
        say("intervention " + std::to_string(counts_.interventions) + ": " + i.reason);
    }
}

void ArenaKeeper::journal_homing(const HomingResult& r, const std::string& what, const HomingTarget* target) {
    if (r.legs == 0 && r.success) return;  // already there: no walk
    JournalEvent e;
    e.kind = "homing";
    e.reason = what + (r.success ? ": reached" : ": failed: " + r.reason);
    std::string d = r.detail_json();
    if (target)
        d.insert(1, "\"target\":{\"x_mm\":" + plain_number(target->x_mm, 4) +
                        ",\"y_mm\":" + plain_number(target->y_mm, 4) +
                        ",\"heading_deg\":" + plain_number(target->heading_rad * 180 / M_PI, 4) +
                        ",\"heading_tol_deg\":" + plain_number(target->heading_tol_rad * 180 / M_PI, 3) + "},");
    d.insert(1, "\"walk\":\"" + what + "\",");
    e.detail_json = d;
    e.trial_id = 0;
    journal_.commit_event(e);
    ++counts_.homing_walks;
    if (!r.success) ++counts_.homing_failures;
    if (r.distance_mm >= opt_.budget.stuck_mm) ++counts_.walks_moved;
    counts_.homing_s += r.time_s;
    counts_.homing_mj += r.energy_mj;
    counts_.homing_mm += r.distance_mm;
}

void ArenaKeeper::rescue(const std::string& reason, bool fall) {
    if (fall) {
        // It cannot walk: fallen (or stuck for good). The gait of the trial before is marked.
        ++counts_.falls;
        JournalEvent e;
        e.kind = "fall";
        e.reason = reason;
        e.detail_json = "{\"gait\":" + std::to_string(last_gait_) + "}";
        e.trial_id = last_trial_id_;
        journal_.commit_event(e);
    }
    say("asking for a rescue: " + reason);
    assistance_.rescue(reason);
    journal_interventions(last_trial_id_);
    pose_.heading_known = false;
}

bool ArenaKeeper::probe_heading(RobotPose& here) {
    for (int dir : {1, -1}) {
        ++counts_.probes;
        HomingResult r;
        r.start_x_mm = here.x_mm;
        r.start_y_mm = here.y_mm;
        try {
            walk_.probe(here, r, dir * opt_.probe_cycles);
            r.success = true;
        } catch (const TrialFailure& e) {
            robot_.stop();
            r.reason = e.what();  // against a wall, perhaps: the other way
        }
        r.end = here;
        r.end_x_mm = here.x_mm;
        r.end_y_mm = here.y_mm;
        journal_homing(r, "probe");
        if (r.success) return true;
    }
    return false;
}

void ArenaKeeper::probe_gait(RobotPose& here, const Genes& genes, int gait, int direction) {
    ++counts_.gait_probes;
    const int cycles = std::max(1, opt_.planner.probe_cycles);
    const double before = here.heading_rad;
    HomingResult r;
    r.start_x_mm = here.x_mm;
    r.start_y_mm = here.y_mm;
    TravelMeasurement m;
    try {
        m = walk_.gait_probe(here, r, genes, cycles, direction);
        r.success = true;
    } catch (const TrialFailure& e) {
        robot_.stop();
        r.reason = e.what();
    }
    r.end = here;
    r.end_x_mm = here.x_mm;
    r.end_y_mm = here.y_mm;
    journal_homing(r, "gait probe");
    if (!r.success) return;  // nothing learnt; the next plan probes again
    if (!m.ok) {
        model(gait, direction).add(0, 0, m.stride_mm, -1, false);  // it does not walk: any spot will do
        return;
    }
    const double travel = before + (direction < 0 ? M_PI : 0);
    model(gait, direction).add(std::remainder(m.start_angle_rad - travel, 2 * M_PI), 0, m.stride_mm, -1, false);
}

int ArenaKeeper::before_trial(const Genes& genes, int gait, int preferred_direction) {
    try {
        return prepare_trial(genes, gait, preferred_direction);
    } catch (const TrialFailure& e) {
        // The rig failed under a homing walk (the link, the camera): the trial that follows
        // fails the same way and the session's fault handling takes it from there.
        robot_.stop();
        say(std::string("homing stopped: ") + e.what());
        pose_.heading_known = false;
        start_heading_known_ = false;
        start_fits_ = false;
        return preferred_direction;
    }
}

int ArenaKeeper::prepare_trial(const Genes& genes, int gait, int preferred_direction) {
    journal_interventions(last_trial_id_);
    period_s_ = genes.T_ms() / 1000.0;
    start_heading_known_ = false;
    start_fits_ = false;
    if (!opt_.keep_in_arena) return preferred_direction;
    RobotPose here;
    try {
        here = walk_.locate();
    } catch (const TrialFailure&) {
        return preferred_direction;  // the camera sees nothing: the trial itself reports it
    }
    here.heading_known = pose_.heading_known;
    here.heading_rad = pose_.heading_rad;
    bool rescued = false;
    int gait_probes = 0, homing_failures = 0;
    TrialPlan plan;
    auto models = [&] {
        std::array<TravelModel, 2> m{model(gait, 1), model(gait, -1)};
        return m;
    };
    auto relocate = [&] {
        try {
            const RobotPose p = walk_.locate();
            here.x_mm = p.x_mm;
            here.y_mm = p.y_mm;
        } catch (const TrialFailure&) {
        }
    };
    // The robot cannot walk: after a wait (a jammed servo frees itself) it is probed again;
    // if it still does not move (fallen), someone must help, once per trial.
    auto fallen = [&](const std::string& reason) {
        if (opt_.immobile_wait_s > 0 && !rescued) {
            say("the robot does not move: standing " + plain_number(opt_.immobile_wait_s) +
                " s before asking for a person");
            robot_.hold_start_pose(opt_.immobile_wait_s);
            relocate();
            here.heading_known = false;
            const bool freed = probe_heading(here);
            JournalEvent e;
            e.kind = "immobile";
            e.reason = reason + (freed ? "; it walked again after " : "; it still did not walk after ") +
                       plain_number(opt_.immobile_wait_s) + " s standing";
            e.detail_json = std::string("{\"wait_s\":") + plain_number(opt_.immobile_wait_s) +
                            ",\"freed\":" + (freed ? "true" : "false") + "}";
            e.trial_id = last_trial_id_;
            journal_.commit_event(e);
            if (freed) return;
        }
        rescue(reason, true);
        rescued = true;
        relocate();
        here.heading_known = false;
    };
    // A homing walk that is stuck (against a wall, perhaps): a probe walk each way frees it or
    // shows that the robot cannot walk.
    auto free_stuck = [&](const HomingResult& r) {
        relocate();
        here.heading_known = false;
        if (probe_heading(here) || rescued) return;
        fallen("homing failed: " + r.reason + "; probe walks both ways did not move it");
    };
    for (int round = 0; round < 10; ++round) {
        const auto m = models();
        plan = plan_trial(opt_.guard, here, m.data(), opt_.cycles, preferred_direction, opt_.planner);
        if (plan.kind == TrialPlan::Kind::go) break;
        if (plan.kind == TrialPlan::Kind::probe) {
            if (probe_heading(here)) continue;
            if (rescued) break;
            fallen("the robot does not move (probe walks both ways)");
            continue;
        }
        if (plan.kind == TrialPlan::Kind::gait_probe) {
            if (gait_probes >= 2) break;  // the gait does not say where it goes: go as planned
            if (!plan.target.contains(here.x_mm, here.y_mm)) {
                const HomingResult r = walk_.run(here, plan.target);
                journal_homing(r, "homing", &plan.target);
                here = r.end;
                if (!r.success && r.reason.rfind("stuck", 0) == 0) {
                    free_stuck(r);
                    continue;
                }
                if (!here.heading_known) continue;
            }
            ++gait_probes;
            probe_gait(here, genes, gait, plan.direction);
            continue;
        }
        // Home to the planned start spot, or any spot on the way the trial fits from.
        auto fits_here = [&](const RobotPose& p) {
            return plan_trial(opt_.guard, p, m.data(), opt_.cycles, preferred_direction, opt_.planner).kind ==
                   TrialPlan::Kind::go;
        };
        const HomingResult r = walk_.run(here, plan.target, fits_here);
        journal_homing(r, "homing", &plan.target);
        here = r.end;
        if (r.success) {
            if (!plan.fits || r.legs == 0) break;  // the best spot there is: the guard stops it in time
            continue;
        }
        if (r.reason.rfind("stuck", 0) == 0) {
            free_stuck(r);
            continue;
        }
        if (++homing_failures >= 2) break;
        relocate();
    }
    pose_ = here;
    if (plan.kind != TrialPlan::Kind::go && here.heading_known) {
        // No spot fits the whole trial, or homing did not get there: the way with the most
        // room for the predicted path (the boundary guard stops it in time).
        const auto m = models();
        double best = -std::numeric_limits<double>::infinity();
        const int dir = preferred_direction < 0 ? -1 : 1;
        for (int d : {dir, -dir}) {
            const TravelModel& tm = m[d > 0 ? 0 : 1];
            if (!tm.known) continue;  // a direction not walked yet may go anywhere
            double free = 0;
            path_fits(opt_.guard, tm, here.x_mm, here.y_mm, here.heading_rad, d, opt_.cycles, opt_.planner, &free);
            if (free > best) {
                best = free;
                plan.direction = d;
            }
        }
        ++counts_.unplanned;
        start_fits_ = false;
        say(std::string("trial planned without room (") + plan_name(plan.kind) + ")");
    }
    start_heading_known_ = here.heading_known;
    start_heading_ = here.heading_rad;
    if (plan.kind == TrialPlan::Kind::go) start_fits_ = true;
    return plan.direction;
}

void ArenaKeeper::after_trial(const TrialRecord& rec, int64_t trial_id) {
    last_trial_id_ = trial_id;
    last_gait_ = rec.label.gait;
    if (start_heading_known_ && opt_.keep_in_arena) {
        // How the gait walked from the heading it started with: its travel model learns.
        const TravelMeasurement m = measure_travel(rec.track, period_s_);
        if (m.ok) {
            const int d = rec.label.direction > 0 ? 1 : -1;
            const double travel = start_heading_ + (d < 0 ? M_PI : 0);
            model(rec.label.gait, d)
                .add(std::remainder(m.start_angle_rad - travel, 2 * M_PI), m.turn_rad_per_cycle, m.stride_mm,
                     m.sway_mm);
        }
    }
    start_heading_known_ = false;
    // With one LED the heading after a trial is not known: the gait may have turned, and a GA
    // gait may travel backwards or sideways under "forward". The next plan probes it with the
    // homing gait, whose forward is known.
    pose_.heading_known = false;
    if (rec.boundary) {
        ++counts_.boundary_ends;
        if (start_fits_) ++counts_.boundary_ends_planned;
        const vision::PoseSample* last = nullptr;
        for (const auto& s : rec.track)
            if (s.valid) last = &s;
        JournalEvent e;
        e.kind = "boundary";
        e.trial_id = trial_id;
        if (last) {
            const double dist = border_distance_mm(opt_.guard.arena, last->x_mm, last->y_mm);
            e.reason = "trial stopped: LED " + plain_number(dist, 3) + " mm from the border at " +
                       nearest_side(opt_.guard.arena, last->x_mm, last->y_mm) + " (margin " +
                       plain_number(opt_.guard.margin_mm) + " mm)";
            e.detail_json = "{\"x_mm\":" + plain_number(last->x_mm) + ",\"y_mm\":" + plain_number(last->y_mm) +
                            ",\"border_mm\":" + plain_number(dist) +
                            ",\"margin_mm\":" + plain_number(opt_.guard.margin_mm) +
                            ",\"walked_s\":" + plain_number(rec.metrics.duration_s) +
                            ",\"d_mm\":" + plain_number(rec.metrics.d_mm) +
                            ",\"planned_to_fit\":" + (start_fits_ ? "true" : "false") + "}";
        } else {
            e.reason = "trial stopped at the border";
        }
        journal_.commit_event(e);
    }
    journal_interventions(trial_id);
}

}  // namespace gl::trainer
