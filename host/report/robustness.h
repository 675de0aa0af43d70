// The robustness test of the eight-legged seed (spec §8): re-score gaits (a session's best, or
// a given gait) with an added payload on the body. For every payload one rig is built (for
// the sim: a rig::Rig with RigSpec.payload_g), each gait is run `repeats` times through the
// trainer's TrialRunner with the session's trial and fitness settings, invalid attempts are
// retried up to trial.max_retries times, and the per-payload means of score, speed and energy
// are recorded (DIR/robustness.csv, a table in comparison.html, and printed).
#pragma once
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "config/session_config.h"
#include "trainer/genes.h"
#include "trainer/robot_interface.h"
#include "vision/pose_stream.h"

namespace gl::report {

struct RobustnessGait {
    std::string label;  // e.g. "active seed 1 gait 137" or the --gait text
    trainer::Genes genes;
};

// What one payload's trials run against: a robot and the pose stream that tracks it (the CLI
// gives a rig::Rig, the tests the analytic robot model).
class TrialRig {
public:
    virtual ~TrialRig() = default;
    virtual trainer::TrialRobot& robot() = 0;
    virtual vision::PoseStream& poses() = 0;
};
using RigFactory = std::function<std::unique_ptr<TrialRig>(double payload_g)>;

struct RobustnessTrial {
    std::string gait;
    double payload_g = 0;
    int repeat = 0, attempt = 0;
    bool valid = false;
    std::string reason;
    double score = 0, v_mm_s = 0, d_mm = 0, w_mj = 0;
};

struct RobustnessRow {
    std::string gait;
    trainer::Genes genes;
    double payload_g = 0;
    int valid = 0, attempts = 0;
    // Means (and the score's sample standard deviation) over the valid repeats.
    double score = 0, score_sd = 0, v_mm_s = 0, d_mm = 0, w_mj = 0;
};

struct RobustnessResult {
    std::vector<RobustnessTrial> trials;  // every attempt, in run order
    std::vector<RobustnessRow> rows;      // per (gait, payload), gait-major
};

// log: one line per attempt (nullptr: quiet).
RobustnessResult run_robustness(const std::vector<RobustnessGait>& gaits, const std::vector<double>& payloads_g,
                                int repeats, const config::SessionConfig& cfg, const RigFactory& make_rig,
                                std::FILE* log = nullptr);

// Per-attempt CSV: gait,payload_g,repeat,attempt,valid,reason,d_mm,v_mm_s,w_mj,score
std::string robustness_csv(const RobustnessResult& r);
// Plain text table of the rows (for the console).
std::string robustness_text(const RobustnessResult& r);
// <table id="robustness"> of the rows.
std::string robustness_html(const RobustnessResult& r);

}  // namespace gl::report
