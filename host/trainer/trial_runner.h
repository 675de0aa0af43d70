// One trial attempt of spec §6: start pose, SET_GAIT, START_TRIAL for `cycles` T, the pose
// stream until 7T has elapsed (camera time base) or the robot stopped moving (net displacement
// below the threshold over the window: the robot is stopped early), then TRIAL_DONE for the
// energy, then the fitness. Measurement failures give an invalid record with the reason.
// With a boundary guard set, a valid sample within its margin of the arena border stops the
// robot too (end reason `boundary`); such a trial is scored on its partial track with the score
// scaled by the fraction of the 7 T it walked (docs/spec-readings.md, "Trainer: trial protocol").
#pragma once
#include <string>
#include "config/session_config.h"
#include "trainer/boundary_guard.h"
#include "trainer/fitness.h"
#include "trainer/robot_interface.h"
#include "trainer/track.h"
#include "vision/pose_stream.h"

namespace gl::trainer {

struct TrialRecord {
    TrialLabel label;
    bool valid = false;
    std::string reason;       // why invalid; empty when valid
    bool non_motion = false;  // ended early by the non-motion rule
    bool boundary = false;    // ended early by the boundary guard
    TrackMetrics metrics;
    double w_mj = 0, charge_mas = 0, robot_duration_s = 0;
    double score = 0;  // meaningful only when valid
    std::string end_reason, telemetry;
    std::string wall_time;  // when the attempt started (utc_timestamp())
    Track track;
};

class TrialRunner {
public:
    TrialRunner(const config::TrialConfig& trial, const config::FitnessConfig& fitness, TrialRobot& robot,
                vision::PoseStream& poses)
        : trial_(trial), fitness_(fitness), robot_(robot), poses_(poses) {}

    // Never throws for measurement failures (they come back as an invalid record).
    TrialRecord run(const Genes& genes, const TrialLabel& label);
    void set_boundary(const BoundaryGuard& guard) { boundary_ = guard; }

private:
    void collect_track(const Genes& genes, TrialRecord& rec);

    config::TrialConfig trial_;
    config::FitnessConfig fitness_;
    TrialRobot& robot_;
    vision::PoseStream& poses_;
    BoundaryGuard boundary_;
};

}  // namespace gl::trainer
