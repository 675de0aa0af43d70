#include "trainer/fault_policy.h"

namespace gl::trainer {

const char* to_string(Condition c) {
    switch (c) {
    case Condition::none: return "none";
    case Condition::camera: return "camera";
    case Condition::led_not_visible: return "led_not_visible";
    case Condition::board: return "board";
    case Condition::battery: return "battery";
    case Condition::jammed: return "jammed";
    case Condition::fallen: return "fallen";
    case Condition::repeated_failures: return "repeated_failures";
    case Condition::operator_pause: return "operator";
    }
    return "?";
}

const char* to_string(FaultKind k) {
    switch (k) {
    case FaultKind::none: return "none";
    case FaultKind::camera: return "camera";
    case FaultKind::led_lost: return "led_lost";
    case FaultKind::link: return "link";
    case FaultKind::board_reset: return "board_reset";
    case FaultKind::battery: return "battery";
    case FaultKind::over_current: return "over_current";
    case FaultKind::stuck: return "stuck";
    }
    return "?";
}

namespace {
bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
bool contains(const std::string& s, const char* p) { return s.find(p) != std::string::npos; }
}  // namespace

void FaultPolicy::reset_streaks() {
    non_motion_gaits_ = 0;
    last_non_motion_gait_ = 0;
    led_lost_ = 0;
    overcurrent_ = 0;
}

void FaultPolicy::robot_walked() {
    non_motion_gaits_ = 0;
    last_non_motion_gait_ = 0;
}

Verdict FaultPolicy::classify(const TrialRecord& rec) {
    Verdict v;
    if (rec.valid) {
        led_lost_ = 0;
        overcurrent_ = 0;
        if (!rec.non_motion) {
            non_motion_gaits_ = 0;
            last_non_motion_gait_ = 0;
            return v;
        }
        // The repeats of one gait come in a row; a gait that stands still does so every time.
        // Only non-motion of different gaits in a row says the robot cannot walk at all.
        if (rec.label.gait != last_non_motion_gait_) ++non_motion_gaits_;
        last_non_motion_gait_ = rec.label.gait;
        if (non_motion_gaits_ >= cfg_.non_motion_in_a_row) {
            v.fault = FaultKind::stuck;
            v.invalidate = true;
            v.in_a_row = non_motion_gaits_;
            v.reason = "stuck or fallen: non-motion ends of " + std::to_string(non_motion_gaits_) +
                       " gaits in a row while the board walked";
            v.pause = Condition::fallen;
        }
        return v;
    }

    const std::string& r = rec.reason;
    if (rec.end_reason == "low_battery" || contains(r, "low_battery") || contains(r, "battery low")) {
        v.fault = FaultKind::battery;
        v.reason = r;
        v.pause = Condition::battery;
    } else if (starts_with(r, "board reset")) {
        // The board is back (it sent HELLO); what reset it decides whether to pause (brown-out).
        v.fault = FaultKind::board_reset;
        v.reason = r;
    } else if (starts_with(r, "link lost") || contains(r, ": failsafe") || starts_with(r, "no TRIAL_DONE")) {
        v.fault = FaultKind::link;
        v.reason = r;
        v.pause = Condition::board;
    } else if (starts_with(r, "tracking lost: no pose sample") || starts_with(r, "camera gap")) {
        v.fault = FaultKind::camera;
        v.reason = r;
        v.pause = Condition::camera;
    } else if (starts_with(r, "tracking lost")) {
        // The camera delivers frames, but the LED was lost while the robot walked.
        ++led_lost_;
        v.fault = FaultKind::led_lost;
        v.in_a_row = led_lost_;
        v.reason = r;
        if (led_lost_ >= cfg_.led_lost_in_a_row) {
            v.reason =
                "fallen or out of view: LED lost in " + std::to_string(led_lost_) + " trials in a row (" + r + ")";
            v.pause = Condition::fallen;
        }
    } else if (rec.end_reason == "over_current" || contains(r, "over-current") || contains(r, "over_current")) {
        ++overcurrent_;
        v.fault = FaultKind::over_current;
        v.in_a_row = overcurrent_;
        v.reason = r;
        if (overcurrent_ >= cfg_.overcurrent_in_a_row) {
            v.reason = "jammed or stalled servo: over-current in " + std::to_string(overcurrent_) +
                       " trials in a row (" + r + ")";
            v.pause = Condition::jammed;
        }
    }
    return v;
}

}  // namespace gl::trainer
