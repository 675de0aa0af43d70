// The servo battery as the host sees it (issue 14 item 5): the board's TELEMETRY bus voltage
// at rest (servos off) before each trial, and the trend of the mean voltage under load over the
// last trials, so a session pauses before a trial that the firmware's low-battery cut-off
// (4300 mV on 20 ticks in a row, docs/protocol.md) would end, not after. A reading with the
// servos on (holding a pose, slewing) and a trial's minimum are single samples of a sagging
// supply: they are journaled, not judged. After a swap, a paused session waits until the supply
// at rest has read at least resume_mv for recover_s.
#pragma once
#include <deque>
#include <optional>
#include <string>
#include "config/session_config.h"
#include "trainer/rig_probe.h"

namespace gl::trainer {

constexpr double kFirmwareLowBatteryMv = 4300;

class BatteryMonitor {
public:
    explicit BatteryMonitor(const config::FaultConfig& cfg) : cfg_(cfg) {}

    // An attempt's TELEMETRY summary (rig/link_trial_robot.cpp: "... mean_bus_mv=N ...") adds the
    // mean voltage under load to the trend; a summary without it (no telemetry) adds nothing.
    void trial_finished(const std::string& telemetry_summary);
    // A figure of the summary ("min_bus_mv", "mean_bus_mv"); nullopt when absent or 0 (no frames).
    static std::optional<double> summary_figure(const std::string& telemetry_summary, const std::string& key);

    // Before a trial: the reason to pause, or nullopt when the battery will last the trial.
    std::optional<std::string> check(const std::optional<BatteryReading>& now) const;
    // The mean voltage under load the next trial is expected to have (NAN: fewer than 3 trials known).
    double predicted_next_min_mv() const;

    // While paused: feed readings; true once the supply has stayed at or above resume_mv for
    // recover_s (then the trend starts over: a new battery).
    bool recovered(const std::optional<BatteryReading>& now, double now_s);
    void reset();

private:
    config::FaultConfig cfg_;
    std::deque<double> load_mv_;  // mean under load per trial, oldest first (the last kTrend)
    std::optional<double> good_since_s_;
};

}  // namespace gl::trainer
