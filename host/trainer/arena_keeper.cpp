#include "trainer/arena_keeper.h"
#include <cmath>
#include "trainer/plain_number.h"

namespace gl::trainer {
namespace {

const char* plan_name(TrialPlan::Kind k) {
    switch (k) {
    case TrialPlan::Kind::go: return "go";
    case TrialPlan::Kind::probe: return "probe";
    case TrialPlan::Kind::home: return "home";
    }
    return "?";
}

}  // namespace

ArenaKeeper::ArenaKeeper(ArenaKeeperOptions opt, TrialRobot& robot, vision::PoseStream& poses, Journal& journal,
                         Assistance& assistance, std::function<void(double, double)> steer, ProgressReporter* progress)
    : opt_(std::move(opt)),
      robot_(robot),
      poses_(poses),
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

void ArenaKeeper::journal_homing(const HomingResult& r, const std::string& what) {
    if (r.legs == 0 && r.success) return;  // already there: no walk
    JournalEvent e;
    e.kind = "homing";
    e.reason = what + (r.success ? ": reached" : ": failed: " + r.reason);
    std::string d = r.detail_json();
    d.insert(1, "\"walk\":\"" + what + "\",");
    e.detail_json = d;
    e.trial_id = 0;
    journal_.commit_event(e);
    ++counts_.homing_walks;
    if (!r.success) ++counts_.homing_failures;
    counts_.homing_s += r.time_s;
    counts_.homing_mj += r.energy_mj;
    counts_.homing_mm += r.distance_mm;
}

void ArenaKeeper::rescue(const std::string& reason) {
    say("asking for a rescue: " + reason);
    assistance_.rescue(reason);
    journal_interventions(last_trial_id_);
    pose_.heading_known = false;
}

int ArenaKeeper::before_trial(const Genes& genes, int gait, int preferred_direction) {
    journal_interventions(last_trial_id_);
    if (!opt_.keep_in_arena) return preferred_direction;
    RobotPose here;
    try {
        here = walk_.locate();
    } catch (const TrialFailure&) {
        return preferred_direction;  // the camera sees nothing: the trial itself reports it
    }
    here.heading_known = pose_.heading_known;
    here.heading_rad = pose_.heading_rad;
    const auto it = walked_.find(gait);
    const double expected = expected_distance_mm(
        genes, opt_.cycles, it == walked_.end() ? std::vector<double>{} : it->second, opt_.planner);
    PathBend bend;
    if (auto b = bend_.find({gait, 1}); b != bend_.end()) bend.forward_rad = b->second;
    if (auto b = bend_.find({gait, -1}); b != bend_.end()) bend.backward_rad = b->second;
    bool rescued = false;
    int probe_dir = 1;
    TrialPlan plan;
    for (int round = 0; round < 6; ++round) {
        plan = plan_trial(opt_.guard, here, expected, preferred_direction, opt_.planner, bend);
        if (plan.kind == TrialPlan::Kind::go) break;
        HomingResult r;
        if (plan.kind == TrialPlan::Kind::probe) {
            ++counts_.probes;
            r.start_x_mm = here.x_mm;
            r.start_y_mm = here.y_mm;
            try {
                walk_.probe(here, r, probe_dir * opt_.probe_cycles);
                r.success = true;
            } catch (const TrialFailure& e) {
                robot_.stop();
                r.reason = e.what();
            }
            r.end = here;
            r.end_x_mm = here.x_mm;
            r.end_y_mm = here.y_mm;
            journal_homing(r, "probe");
            if (r.success) continue;
            if (probe_dir > 0) {
                probe_dir = -1;  // against a wall, perhaps: the other way
                continue;
            }
            if (rescued) break;
            rescue("the robot does not move (probe walks both ways): " + r.reason);
            rescued = true;
            probe_dir = 1;
        } else {
            r = walk_.run(here, plan.target);
            journal_homing(r, "homing");
            here = r.end;
            if (r.success && r.legs == 0) {
                // At the best spot there is. With some room, go from here (the guard stops the
                // trial in time); with next to none, that is a robot someone must turn round.
                const double room = std::max(plan.room_forward_mm, plan.room_backward_mm);
                if (room >= opt_.min_room_fraction * plan.need_mm || rescued) break;
                rescue("no room for the trial: " + plain_number(room, 3) + " mm along the robot's heading, " +
                       plain_number(plan.need_mm, 3) + " mm needed");
                rescued = true;
            } else if (r.success) {
                continue;
            } else {
                if (rescued) break;
                rescue("homing failed: " + r.reason);
                rescued = true;
            }
        }
        try {
            const RobotPose p = walk_.locate();
            here.x_mm = p.x_mm;
            here.y_mm = p.y_mm;
        } catch (const TrialFailure&) {
        }
        here.heading_known = pose_.heading_known;
    }
    pose_ = here;
    start_heading_known_ = here.heading_known;
    start_heading_ = here.heading_rad;
    if (plan.kind == TrialPlan::Kind::home && pose_.heading_known) {
        // Still no room: go the way with more; the boundary guard stops it in time.
        const TrialPlan p = plan_trial(opt_.guard, here, expected, preferred_direction, opt_.planner, bend);
        return p.room_forward_mm >= p.room_backward_mm ? 1 : -1;
    }
    if (plan.kind != TrialPlan::Kind::go) say(std::string("trial planned without room (") + plan_name(plan.kind) + ")");
    return plan.direction;
}

void ArenaKeeper::after_trial(const TrialRecord& rec, int64_t trial_id) {
    last_trial_id_ = trial_id;
    if (start_heading_known_ && opt_.keep_in_arena) {
        // The bend: the chord of the walked path against the start heading (or its reverse).
        const vision::PoseSample *first = nullptr, *last = nullptr;
        for (const auto& s : rec.track)
            if (s.valid) {
                if (!first) first = &s;
                last = &s;
            }
        if (first && std::hypot(last->x_mm - first->x_mm, last->y_mm - first->y_mm) >= 40) {
            const double chord = std::atan2(last->y_mm - first->y_mm, last->x_mm - first->x_mm);
            const double travel = rec.label.direction > 0 ? start_heading_ : start_heading_ + M_PI;
            const double b = std::remainder(chord - travel, 2 * M_PI);
            const std::pair<int, int> key{rec.label.gait, rec.label.direction > 0 ? 1 : -1};
            const int n = ++bends_[key];
            bend_[key] += (b - bend_[key]) / n;
        }
    }
    start_heading_known_ = false;
    // With one LED the heading after a trial is not known: the gait may have turned, and a GA
    // gait may travel backwards or sideways under "forward". The next plan probes it with the
    // homing gait, whose forward is known.
    pose_.heading_known = false;
    if (rec.valid && !rec.boundary && !rec.non_motion) walked_[rec.label.gait].push_back(rec.metrics.d_mm);
    if (rec.boundary) {
        ++counts_.boundary_ends;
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
                            ",\"d_mm\":" + plain_number(rec.metrics.d_mm) + "}";
        } else {
            e.reason = "trial stopped at the border";
        }
        journal_.commit_event(e);
    }
    journal_interventions(trial_id);
}

}  // namespace gl::trainer
