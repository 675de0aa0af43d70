// Tells a fault of the rig from a bad gait (issue 14 item 5, docs/faults.md): each finished
// attempt is classified, before it is journaled, into
//   - a plain result (valid, scored; or a measurement failure that is retried),
//   - a fault: the attempt is never scored and is retried, and the session may have to pause
//     until a condition clears (camera, board, battery, a jam, a fall).
// A single symptom that a gait can cause by itself (a non-motion end, the LED lost, an
// over-current) counts only when it repeats: over different gaits for non-motion, in a row for
// the others. The reasons come from the TrialRunner and rig/link_trial_robot.cpp, whose texts
// are part of this contract (tests/trainer/test_fault_policy.cpp).
#pragma once
#include <string>
#include "config/session_config.h"
#include "trainer/trial_runner.h"

namespace gl::trainer {

// What a paused session waits for.
enum class Condition {
    none,
    camera,             // no frames: reopened with back-off until frames arrive
    led_not_visible,    // frames but no LED before a trial: the robot is out of view or fallen
    board,              // the link is gone: the board is searched for (port, USB serial) and reconnected
    battery,            // supply low: servos released until a fresh battery reads above resume_mv
    jammed,             // over-current / stalled servo in a row: a person frees it (or auto_retry_s)
    fallen,             // non-motion of several gaits, or the LED lost while walking, in a row
    repeated_failures,  // one repeat failed max_retries + 1 times for a reason none of the above names
    operator_pause,     // gaitlab pause DIR
};
const char* to_string(Condition c);

// Kinds of fault the journal names (event kind "fault", detail "fault").
enum class FaultKind { none, camera, led_lost, link, board_reset, battery, over_current, stuck };
const char* to_string(FaultKind k);

struct Verdict {
    FaultKind fault = FaultKind::none;  // none: a plain result
    bool invalidate = false;            // a valid-looking attempt must not be scored
    std::string reason;                 // one line: the fault, or why it was invalidated
    Condition pause = Condition::none;  // pause before the next trial
    int in_a_row = 0;                   // how often the symptom repeated (streak faults)
};

class FaultPolicy {
public:
    explicit FaultPolicy(const config::FaultConfig& cfg) : cfg_(cfg) {}
    // Classifies a finished attempt; keeps the streaks of repeated symptoms.
    Verdict classify(const TrialRecord& rec);
    // A pause ended (condition cleared or operator): the robot was looked at, streaks start over.
    void reset_streaks();
    // The robot walked with the homing gait since the last attempt: it is neither stuck nor
    // fallen, whatever the gaits did (the non-motion streak starts over).
    void robot_walked();

private:
    config::FaultConfig cfg_;
    int non_motion_gaits_ = 0, last_non_motion_gait_ = 0;
    int led_lost_ = 0, overcurrent_ = 0;
};

}  // namespace gl::trainer
