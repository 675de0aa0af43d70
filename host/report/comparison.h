// DIR/comparison.html of `gaitlab experiment`: the paper's experiment pair (active back vs
// passive back, its Fig. 8) over several GA seeds. Per arm and generation, across the seeds
// whose session reached that generation: mean, sample standard deviation, min and max of the
// best score so far, and the mean of the generations' mean scores; the final best gait of
// every sub-session; optionally the payload robustness table. Self-contained like report.html.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "report/robustness.h"

namespace gl::report {

struct ArmSession {
    std::string arm;  // "active", "passive"
    unsigned long long seed = 0;
    std::string dir;  // the sub-session directory (DIR/active-seed1)
};

struct ArmGeneration {
    int generation = 0;
    int n = 0;                                  // seeds with a best-so-far score at this generation
    double mean = 0, sd = 0, min = 0, max = 0;  // of the best score so far
    int n_mean = 0;                             // seeds with a scored gait in this generation
    double mean_of_means = 0;                   // mean over those seeds of the generation's mean score
};

struct ArmStats {
    std::string arm;
    std::vector<ArmGeneration> generations;  // 1..the longest session of the arm
};

// Arms in order of first appearance; sessions without a journal are skipped.
std::vector<ArmStats> compare_arms(const std::vector<ArmSession>& sessions);

// Writes DIR/comparison.html (plots' files in DIR/comparison-data/) and returns its path.
std::string write_comparison(const std::vector<ArmSession>& sessions, const std::string& dir,
                             const RobustnessResult* robustness = nullptr);

}  // namespace gl::report
