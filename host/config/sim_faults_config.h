// The `[sim.faults]` table of a session file: the faults the sim world injects
// (simworld::SimFaultOptions, host/simworld/sim_faults.h, has the meaning of every field). Read
// by read_sim_faults() (sim_faults_file.h); `gaitlab train --sim-fault KEY=VALUE` overrides a
// key. The defaults are no faults. A real robot ignores the table.
#pragma once
#include <string>
#include <vector>

namespace gl::config {

struct FaultTimesConfig {
    std::vector<double> at_s;  // KEY_at: board seconds since start (a number or an array)
    double per_hour = 0;       // KEY_per_hour
};

struct SimFaultsConfig {
    double battery_mah = 0;  // 0: the ideal supply
    int battery_cells = 4;
    double battery_cell_ohm = 0.03;
    double battery_soc = 1.0;  // at start and after a swap
    double board_ma = 0;
    bool board_on_pack = false;
    double brownout_v = 2.7;
    FaultTimesConfig camera_stop;
    double camera_stop_s = 5;
    FaultTimesConfig camera_gone;
    double camera_gone_s = 0;
    double camera_dropout = 0;  // per frame
    // When frames reach the host (simworld::FrameDeliveryOptions): the delay after exposure
    // (< 0: drawn per session from the seed, 50-150 ms), its jitter, frames held up by a hiccup.
    double camera_latency_s = 0;
    double camera_latency_jitter_s = 0;
    double camera_late_probability = 0;
    double camera_late_s = 0.2;
    double to_board_drop = 0, to_board_corrupt = 0, to_host_drop = 0, to_host_corrupt = 0;
    FaultTimesConfig reset;
    std::string reset_cause = "watchdog";  // or "external"
    FaultTimesConfig replug;
    double replug_gap_s = 1.0;
    FaultTimesConfig jam;
    int jam_channel = 2;
    double jam_s = 0;
    FaultTimesConfig push;
    double push_ns = 0.4;
};

}  // namespace gl::config
