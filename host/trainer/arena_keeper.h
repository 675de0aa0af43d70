// The arena keeper: keeps the robot in the arena between trials without anyone touching it,
// and counts and journals whenever someone did.
//   Before each trial: journals the carries the world reports (Assistance::take_interventions,
//   events of kind `intervention`); finds the robot (camera) and its heading (the motion of the
//   last trial or homing walk, else a short probe walk); plans the trial (trainer/trial_planner.h)
//   and, when it does not fit from where the robot stands, walks the robot to a start zone
//   (trainer/homing.h; an event of kind `homing`, never scored). A homing walk that fails asks
//   for a rescue (Assistance::rescue: a counted, journaled intervention).
//   After each trial: the gait's walked distance and bend for the planner, an event of kind
//   `boundary` when the guard ended it. The heading is then unknown (one LED cannot see a turn,
//   and a GA gait's forward may not be the robot's), so the next trial starts with a probe walk
//   of the homing gait.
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
    int cycles = 7;             // of a trial (the planner's expected distance)
    PlannerConfig planner;
    Genes homing_gait;
    HomingParams homing;
    HomingBudget budget;
    int probe_cycles = 2;
    // Homing cannot make more room than this fraction of what the trial needs: a rescue.
    double min_room_fraction = 0.3;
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
    void journal_homing(const HomingResult& r, const std::string& what);
    void rescue(const std::string& reason);
    void say(const std::string& text);

    ArenaKeeperOptions opt_;
    TrialRobot& robot_;
    vision::PoseStream& poses_;
    Journal& journal_;
    Assistance& assistance_;
    ProgressReporter* progress_;
    HomingWalk walk_;
    RobotPose pose_;                              // the last known pose and heading
    std::map<int, std::vector<double>> walked_;   // gait -> distances of its full-length trials
    std::map<std::pair<int, int>, double> bend_;  // (gait, direction) -> its trials' bend (mean)
    std::map<std::pair<int, int>, int> bends_;    // ... over this many trials
    bool start_heading_known_ = false;            // of the trial about to run
    double start_heading_ = 0;
    HookCounts counts_;
    int64_t last_trial_id_ = 0;  // carries found before a trial followed this one
};

}  // namespace gl::trainer
