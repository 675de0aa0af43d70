// What the session loop calls around each trial beyond running it (trainer/session_runner.h):
// before it, to get the robot ready and choose the trial's direction; after it is journaled,
// with its record. The arena keeper (trainer/arena_keeper.h) implements it: interventions,
// homing, trial planning and the boundary guard.
#pragma once
#include <cstdint>
#include "trainer/boundary_guard.h"
#include "trainer/genes.h"
#include "trainer/trial_runner.h"

namespace gl::trainer {

struct HookCounts {
    int interventions = 0;  // carries of the robot by someone's hand (or the sim's experimenter)
    int falls = 0;          // ... of them for a robot that could not walk (`fall` events)
    int homing_walks = 0, homing_failures = 0, probes = 0, gait_probes = 0;
    int walks_moved = 0;                                // homing and probe walks that moved the robot (it is not stuck)
    double homing_s = 0, homing_mj = 0, homing_mm = 0;  // robot time, energy, LED distance, summed
    int boundary_ends = 0;
    int boundary_ends_planned = 0;  // ... of trials planned from a spot their path fits from
    int unplanned = 0;              // trials that went without a start spot that fits their predicted path
};

class TrialHooks {
public:
    virtual ~TrialHooks() = default;
    // Before an attempt of gait `gait` (session-wide index): returns the trial's direction
    // (+1 / -1); preferred is the session's alternating choice.
    virtual int before_trial(const Genes& genes, int gait, int preferred_direction) = 0;
    // After the attempt was journaled as trial_id.
    virtual void after_trial(const TrialRecord& rec, int64_t trial_id) = 0;
    // The guard the trial runner applies (disabled: none).
    virtual BoundaryGuard boundary() const = 0;
    virtual HookCounts counts() const = 0;
};

}  // namespace gl::trainer
