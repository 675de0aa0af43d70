// Homing: the robot walks itself back to a start zone between trials with a known reliable
// gait, steering closed-loop on the camera; never scored. Two parts:
//
// next_homing_step(): the controller, a pure function. From where the robot is (camera), which
// way it faces (estimated from its own motion: the LED is a point, so the heading comes from
// the last straight walk and, after a turn in place, from the turn rate) and the target zone, it
// gives the next short leg: walk forward or backward (steering towards the zone when the robot
// can steer), turn in place towards the zone or to the zone's heading, or arrived.
//
// HomingWalk: the driver. It runs those legs on a TrialRobot (each leg is a short trial of the
// homing gait, its energy from TRIAL_DONE), reads the camera between legs, re-estimates the
// heading from each walk leg and the turn rate from the heading change across turns, arrives
// only with a heading measured after the last turn (a one-cycle walk checks it), and stops with
// a failure when the robot does not get there:
// stuck (a walk leg that barely moved it), no progress (walk legs in a row that brought it no
// nearer), or the time or energy budget spent.
#pragma once
#include <functional>
#include <string>
#include "trainer/genes.h"
#include "trainer/robot_interface.h"
#include "trainer/travel_model.h"
#include "trainer/trial_planner.h"
#include "vision/pose_stream.h"

namespace gl::trainer {

struct HomingParams {
    bool can_steer = false;           // per-side stride scale available (TrialRobot steering)
    double stride_mm_per_cycle = 25;  // nominal; the walk updates it from each straight leg
    double turn_rad_per_cycle =
        0.25;  // turn in place (100 / -100 %): the trot turns 13-16 deg/cycle in the twin; updated likewise
    int max_cycles_per_leg = 3;
    double min_turn_pct = 50;    // a turn of less than one cycle scales the strides down to this
    double steer_gain = 1.2;     // % of stride difference per degree of bearing error / 100
    double walk_cone_rad = 0.6;  // walk (steering) when the bearing is within this of the axis
};

struct HomingStep {
    enum class Kind { arrived, walk, turn };
    Kind kind = Kind::arrived;
    int direction = 1;                       // walk: +1 forward, -1 backward
    double left_pct = 100, right_pct = 100;  // per-side stride scale (turn: opposite signs)
    int cycles = 1;
    double expected_turn_rad = 0;  // what the leg should turn the heading by (dead reckoning)
};

// pose.heading_known must be true (a probe leg comes first otherwise).
HomingStep next_homing_step(const RobotPose& pose, const HomingTarget& target, const HomingParams& params);

struct HomingBudget {
    double max_time_s = 60;         // robot time of the walk's legs
    double max_energy_mj = 200000;  // about six trials of the trot in the twin
    int max_legs = 40;
    double stuck_mm = 8;       // a walk leg moving the LED less than this: stuck
    double heading_mm = 20;    // a walk leg must move it this far for its chord to be the heading
    int no_progress_legs = 4;  // this many walk legs in a row without getting nearer (10 mm, or
                               // a fifth of the distance left when that is less)
};

struct HomingResult {
    bool success = false;
    std::string reason;  // failure: stuck, no progress, budget; empty on success
    double time_s = 0, energy_mj = 0, distance_mm = 0;
    int legs = 0;
    double start_x_mm = 0, start_y_mm = 0, end_x_mm = 0, end_y_mm = 0;
    RobotPose end;                    // where it ended, with the heading estimate
    std::string detail_json() const;  // the journal's event detail
};

class HomingWalk {
public:
    // steer: sets the per-side stride scale for the following legs (empty: the robot cannot
    // steer, params.can_steer is then ignored).
    HomingWalk(TrialRobot& robot, vision::PoseStream& poses, const Genes& gait, HomingParams params,
               HomingBudget budget, std::function<void(double left_pct, double right_pct)> steer = {});

    // The robot's position now (a fresh sample; throws TrialFailure when the camera gives none).
    RobotPose locate(double timeout_s = 1.0);
    // One straight leg (forward with cycles > 0, backward with < 0) to see which way the robot
    // faces: pose gets the heading. Counted in the result's time, energy and distance.
    void probe(RobotPose& pose, HomingResult& result, int cycles = 2);
    // Walks `gait` (not the homing gait) for cycles in direction from pose: where it went (the
    // chord's angle and length per cycle; ok = false when it moved less than a stuck walk).
    // pose gets the new position; its heading is then unknown. Counted in the result.
    TravelMeasurement gait_probe(RobotPose& pose, HomingResult& result, const Genes& gait, int cycles, int direction);
    // Walks to the target from pose (heading known). Never throws TrialFailure: a failed
    // measurement ends the walk as a failure with its reason. good_enough (optional): a pose
    // on the way that will do as well (the coming trial fits from there); checked, like the
    // zone, with a heading measured after the last turn.
    HomingResult run(const RobotPose& pose, const HomingTarget& target,
                     const std::function<bool(const RobotPose&)>& good_enough = {});

    const HomingParams& params() const { return params_; }

    // Called after every leg (of a walk, a probe or a gait probe) with the step it ran and the
    // poses before and after it: for traces and benchmarks.
    using LegObserver = std::function<void(const HomingStep&, const RobotPose& before, const RobotPose& after)>;
    void set_leg_observer(LegObserver f) { on_leg_ = std::move(f); }

private:
    // One leg; returns the pose after it (heading re-estimated for a walk leg).
    RobotPose leg(const RobotPose& before, const HomingStep& step, HomingResult& result);
    // learn: a leg of the homing gait (its chord is the heading; it updates stride and turn rate).
    RobotPose leg(const RobotPose& before, const HomingStep& step, HomingResult& result, const Genes& gait, bool learn);

    TrialRobot& robot_;
    vision::PoseStream& poses_;
    Genes gait_;
    HomingParams params_;
    HomingBudget budget_;
    std::function<void(double, double)> steer_;
    LegObserver on_leg_;
    // Turn-rate learning: the heading last measured by a walk leg, and the turn cycles
    // commanded since (signed: + counter-clockwise).
    bool measured_ = false;
    double measured_heading_ = 0;
    double turn_cycles_since_ = 0;
};

}  // namespace gl::trainer
