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
    int max_retries = 3;                  // invalid attempts retried this many times, then the session pauses
                                          // (with fault handling) or stops (SessionStalled)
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

// How faults are told from bad gaits and when a paused session goes on by itself
// (host/trainer/fault_policy.h, docs/faults.md).
struct FaultConfig {
    // Battery: a trial is not started when the servo supply at rest is below low_mv or the trend of
    // the lowest voltage under load predicts that the next trial would end below the firmware's
    // cut-off (4300 mV) plus margin_mv. A paused session resumes when the supply at rest has been
    // at or above resume_mv for recover_s (a fresh battery).
    double battery_low_mv = 4500;
    double battery_margin_mv = 100;
    double battery_resume_mv = 4800;
    double battery_recover_s = 10;
    // Repeats of a symptom that make it a fault of the robot rather than a bad gait.
    int non_motion_in_a_row = 3;   // non-motion ends in a row, over different gaits: stuck or fallen
    int led_lost_in_a_row = 2;     // trials with the LED lost while the board walked: fallen
    int overcurrent_in_a_row = 2;  // over-current / stalled servo ends in a row: jammed
    // A paused condition is checked again this often; a camera or board is reopened with a
    // back-off from retry_min_s doubling up to retry_max_s.
    double check_period_s = 2;
    double retry_min_s = 1;
    double retry_max_s = 60;
    // A pause for a condition nothing can measure (a jam, a fall, repeated failures) ends after
    // this long and the session tries again (0: only the operator resumes it).
    double auto_retry_s = 600;
};

// An optional command run with each pause and fault as one JSON object on stdin (e.g. a chat
// message or an e-mail). Empty: none.
struct NotifyConfig {
    std::string command;
    double timeout_s = 5;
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
    FaultConfig faults;
    NotifyConfig notify;
    SimSessionConfig sim;
    SimFaultsConfig sim_faults;  // [sim.faults]: what the sim world injects (none by default)
};

}  // namespace gl::config
