// Every GA and trial setting of spec §6-7, as read from a session file. The defaults (a
// default-constructed SessionConfig) reproduce the paper; see config/session.toml and
// docs/spec-readings.md for how each default was chosen.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include "config/gene_layout.h"
#include "config/sim_faults_config.h"

namespace gl::config {

// Search bounds LB/UB of spec §3 and the genes no operator may change.
struct SearchSpace {
    //                                    T     phi1 psi1  phi2 psi2  phi3 psi3  phi4 psi4  phib psib L
    std::array<double, kGeneCount> lower{300, 0, 0.15, 0, 0.15, 0, 0.15, 0, 0.15, 0, 0, 10};
    std::array<double, kGeneCount> upper{2000, 1, 0.95, 1, 0.95, 1, 0.95, 1, 0.95, 1, 1, 50};
    // A frozen gene keeps this value in every gait of the session (e.g. passive back:
    // phib = psib = 0), named and random gaits included.
    std::array<std::optional<double>, kGeneCount> frozen{};
};

struct GaConfig {
    int generations = 15;  // paper: 15 generations
    int archive_size = 6;  // population = the 6 best gaits seen so far
    // Generation 1: the named gaits below, then first_random random gaits.
    std::vector<std::string> initial_gaits{"walk", "rack", "amble", "canter", "trot", "gallop"};
    int first_random = 4;
    // Every later generation: random / mutation / pairing counts (20 / 40 / 40 % of 10).
    int random_per_generation = 2;
    int mutation_per_generation = 4;
    int pairing_per_generation = 4;
    double rho = 0.2;                   // eq. (2) step as a fraction of UB - LB
    double mutation_probability = 0.5;  // chance that mutation changes each (non-frozen) gene
    uint64_t seed = 1;
};

struct TrialConfig {
    int repeats = 3;                      // each gait is run 3 times, score = mean
    int cycles = 7;                       // a trial lasts 7 T
    double non_motion_threshold_mm = 10;  // net displacement below this ...
    double non_motion_window_s = 2;       // ... over this window ends the trial early
    int max_retries = 3;                  // invalid attempts retried this many times, then the session stops
    bool alternate_direction = true;      // forward, backward, forward, ... so the robot stays in the arena
    double pose_timeout_s = 1.0;          // no pose sample for this long => tracking lost
    double done_timeout_s = 5.0;          // extra wait for TRIAL_DONE beyond 7T
    double settle_s = 0.5;                // hold the start pose this long before starting
    // The boundary guard: a trial ends (reason `boundary`) when the LED comes this close to the
    // arena border (the robot reaches ~95 mm beyond its LED); 0 turns the guard off.
    double boundary_margin_mm = 110;
};

struct FitnessConfig {
    double kv = 2, kd = 1, kw = 1;      // S = v^kv d^kd / (W^kw Lpath)
    double min_distance_mm = 5;         // d below this => S = 0 (no straightness for a standing robot)
    double path_step_mm = 4;            // Lpath resampling step (the de-noising hysteresis)
    int median_window = 5;              // samples; odd
    int smooth_window = 5;              // samples; odd (moving average after the median)
    double max_invalid_fraction = 0.2;  // more tracker-lost samples than this => invalid trial
    double max_gap_s = 0.5;             // a longer run of lost samples => invalid trial
    int min_samples = 10;               // fewer valid samples => invalid track
};

// The sim world's settings that belong to a session ([sim]; ignored on real hardware).
struct SimSessionConfig {
    // The sim's experimenter carries the robot back to the start when it nears the border (every
    // carry counted and journaled as a human intervention); for comparisons with the zero-touch
    // session, where the robot walks itself back. Also `gaitlab train --experimenter`.
    bool experimenter = false;
};

struct SessionConfig {
    std::string name = "session";
    SearchSpace space;
    GaConfig ga;
    TrialConfig trial;
    FitnessConfig fitness;
    SimSessionConfig sim;
    SimFaultsConfig sim_faults;  // [sim.faults]: what the sim world injects (none by default)
};

}  // namespace gl::config
