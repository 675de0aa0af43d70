// One trial attempt of spec §6: start pose, SET_GAIT, START_TRIAL for `cycles` T, the pose
// stream until 7T has elapsed (camera time base) or the robot stopped moving (net displacement
// below the threshold over the window: the robot is stopped early), then TRIAL_DONE for the
// energy, then the fitness. Measurement failures give an invalid record with the reason.
// The camera's latency (a webcam delivers a frame 50-150 ms after its exposure) is measured,
// not assumed: with a stream that has a clock (PoseStream::now_s), the LED's standing place is
// taken from the frames just before START_TRIAL, the trial's board clock starts when START_TRIAL
// is acknowledged, and the frames after it say when the LED left that place (by kOnsetMm). The
// last frame in which it still stood, that late after the start, opens the track window of 7 T:
// the trial's start and end positions and its duration are those of the board's trial,
// whatever the camera's delay. The delay is journaled per trial (TrialRecord::latency_s); a
// trial whose robot did not move uses the median of the session's measurements.
// With a boundary guard set, a valid sample within its margin of the arena border stops the
// robot too (end reason `boundary`); such a trial is scored on its partial track with the score
// scaled by the fraction of the 7 T it walked (docs/spec-readings.md, "Trainer: trial protocol").
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>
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
    // The camera during the attempt: frames dropped and late (vision::FrameCounts), and the
    // latency measured in this trial: START_TRIAL to the delivery of the last frame in which
    // the LED still stood (the camera's delay, plus less than a frame period and the time the
    // gait takes to move the LED kOnsetMm). NaN: not measured (no clock, or no motion seen).
    int64_t frames_dropped = 0, frames_late = 0;
    double latency_s = NAN;
};

// The camera's delivery latency from the trials' motion onsets: the median of the last
// kKept measurements (robust to one trial whose start was slow or noisy).
class LatencyEstimate {
public:
    static constexpr std::size_t kKept = 15;
    void add(double latency_s);
    bool known() const { return !kept_.empty(); }
    double value_s() const;  // 0 while nothing was measured

private:
    std::vector<double> kept_;  // oldest first
};

class TrialRunner {
public:
    TrialRunner(const config::TrialConfig& trial, const config::FitnessConfig& fitness, TrialRobot& robot,
                vision::PoseStream& poses)
        : trial_(trial), fitness_(fitness), robot_(robot), poses_(poses) {}

    // Never throws for measurement failures (they come back as an invalid record).
    TrialRecord run(const Genes& genes, const TrialLabel& label);
    void set_boundary(const BoundaryGuard& guard) { boundary_ = guard; }
    const LatencyEstimate& latency() const { return latency_; }

    // The LED has left its standing place when it is this far from the mean of the
    // kStandingSamples valid samples before START_TRIAL (waited for up to kStandingS).
    static constexpr double kOnsetMm = 2.0;
    static constexpr int kStandingSamples = 3;
    static constexpr double kStandingS = 0.25;
    // A camera later than this is not measured (the motion onset is searched up to it).
    static constexpr double kMaxLatencyS = 0.5;

private:
    // Returns the window's start (stream time base).
    double collect_track(const Genes& genes, TrialRecord& rec, double t_start, const vision::PoseSample& stand);
    // valid = false when too few valid samples came; throws TrialFailure ("camera gap") when too
    // few frames came at all.
    vision::PoseSample standing_place();

    config::TrialConfig trial_;
    config::FitnessConfig fitness_;
    TrialRobot& robot_;
    vision::PoseStream& poses_;
    BoundaryGuard boundary_;
    LatencyEstimate latency_;
};

}  // namespace gl::trainer
