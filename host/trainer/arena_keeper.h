// The arena keeper: keeps the robot in the arena between trials without anyone touching it,
// and counts and journals whenever someone did.
//   Before each trial: journals the carries the world reports (Assistance::take_interventions,
//   events of kind `intervention`); finds the robot (camera) and its heading (a short probe
//   walk of the homing gait, whose forward is known); walks a gait that has not walked yet for
//   a couple of cycles from the arena's middle (a gait probe: where does it go, how far, how
//   much does it turn); plans the trial from the gait's travel model (trainer/trial_planner.h)
//   and, when it does not fit from where the robot stands, walks the robot to the start spot
//   the planner chose (trainer/homing.h). Every such walk is an event of kind `homing`, never
//   scored. A robot that does not move with the homing gait either way, or whose homing walk
//   is stuck, stands for immobile_wait_s and is probed again (an event of kind `immobile`);
//   one that still does not move needs a person: Assistance::rescue (a counted, journaled intervention; a `fall`
//   event names the gait of the trial before, the likely cause). A homing
//   walk that only failed to get there (no progress, budget) is not: the trial goes the way
//   with the most room and the boundary guard stops it in time.
//   After each trial: the gait's travel model learns from the track, an event of kind
//   `boundary` when the guard ended it. The heading is then unknown (one LED cannot see a turn),
//   so the next trial starts with a probe walk of the homing gait.
// With keep_in_arena off (the sim's experimenter keeps the robot in, for comparisons) it only
// counts and journals the interventions; the trials keep the preferred direction.
#pragma once
#include <functional>
#include <map>
#include <vector>
#include "trainer/assistance.h"
#include "trainer/homing.h"
#include "trainer/journal.h"
#include "trainer/progress.h"
#include "trainer/trial_hooks.h"
#include "trainer/trial_planner.h"

namespace gl::trainer {

struct ArenaKeeperOptions {
    bool keep_in_arena = true;  // homing and planning (false: count and journal interventions only)
    BoundaryGuard guard;        // the trial runner's boundary guard, and the planner's rectangle
    int cycles = 7;             // of a trial (the planner's predicted path)
    PlannerConfig planner;
    Genes homing_gait;
    HomingParams homing;
    HomingBudget budget;
    int probe_cycles = 2;  // of a probe walk of the homing gait
    // A robot that the homing gait moves neither way stands this long and is probed again
    // before anyone is asked to help: a servo that jammed for a while frees itself, a fallen
    // robot does not (0: ask at once).
    double immobile_wait_s = 30;
};

class ArenaKeeper : public TrialHooks {
public:
    // steer: the robot's per-side stride scale (empty: the robot cannot steer). progress: for
    // one-line messages (may be null).
    ArenaKeeper(ArenaKeeperOptions opt, TrialRobot& robot, vision::PoseStream& poses, Journal& journal,
                Assistance& assistance, std::function<void(double, double)> steer = {},
                ProgressReporter* progress = nullptr);

    int before_trial(const Genes& genes, int gait, int preferred_direction) override;
    void after_trial(const TrialRecord& rec, int64_t trial_id) override;
    BoundaryGuard boundary() const override { return opt_.guard; }
    HookCounts counts() const override { return counts_; }

    // Journals the carries the world reports now (also done before and after every trial).
    void journal_interventions(int64_t trial_id = 0);
    const RobotPose& last_pose() const { return pose_; }

private:
    void journal_homing(const HomingResult& r, const std::string& what, const HomingTarget* target = nullptr);
    // fall: the robot cannot walk (journaled as a `fall` with the gait of the trial before).
    void rescue(const std::string& reason, bool fall = false);
    void say(const std::string& text);
    // A probe walk of the homing gait (forward, then backward when that did not move it):
    // false when it moved neither way.
    bool probe_heading(RobotPose& here);
    int prepare_trial(const Genes& genes, int gait, int preferred_direction);
    // Walks the gait for the planner's probe cycles and merges what it did into its model.
    void probe_gait(RobotPose& here, const Genes& genes, int gait, int direction);
    TravelModel& model(int gait, int direction) { return models_[{gait, direction > 0 ? 1 : -1}]; }

    ArenaKeeperOptions opt_;
    TrialRobot& robot_;
    Journal& journal_;
    Assistance& assistance_;
    ProgressReporter* progress_;
    HomingWalk walk_;
    RobotPose pose_;                                     // the last known pose and heading
    std::map<std::pair<int, int>, TravelModel> models_;  // (gait, direction) -> how it walks
    bool start_heading_known_ = false;                   // of the trial about to run
    double start_heading_ = 0;
    bool start_fits_ = false;  // the trial about to run was planned from a spot its path fits from
    double period_s_ = 1;      // of the gait about to run
    HookCounts counts_;
    int64_t last_trial_id_ = 0;  // carries found before a trial followed this one
    int last_gait_ = 0;          // ... of this gait
};

}  // namespace gl::trainer
