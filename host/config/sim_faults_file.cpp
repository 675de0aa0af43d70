#include "config/sim_faults_file.h"

#include <limits>

namespace gl::config {
namespace {

constexpr double kMaxTimeS = 1e7;  // ~4 months of board time
constexpr double kMaxRate = 1e6;   // per hour

// KEY_at (a number or an array of numbers, seconds) and KEY_per_hour.
void read_times(const TomlReader& r, const toml::table& t, const std::string& path, const std::string& key,
                FaultTimesConfig& out) {
    const std::string at_key = key + "_at";
    if (const toml::node* n = t.get(at_key)) {
        const std::string full = TomlReader::join(path, at_key);
        out.at_s.clear();
        auto one = [&](const toml::node& v, const std::string& where) {
            const double s = r.number(v, where);
            if (s < 0 || s > kMaxTimeS) r.fail(&v, where, "a time must be in [0, 1e7] seconds");
            out.at_s.push_back(s);
        };
        if (const toml::array* a = n->as_array()) {
            for (size_t i = 0; i < a->size(); ++i) one((*a)[i], full + "[" + std::to_string(i) + "]");
        } else {
            one(*n, full);
        }
    }
    r.read(t, key + "_per_hour", path, out.per_hour, 0.0, kMaxRate);
}

}  // namespace

void read_sim_faults(const TomlReader& r, const toml::table& t, const std::string& path, SimFaultsConfig& f) {
    r.reject_unknown_keys(t, path,
                          {"battery_mah",
                           "battery_cells",
                           "battery_cell_ohm",
                           "battery_soc",
                           "board_ma",
                           "board_on_pack",
                           "brownout_v",
                           "camera_stop_at",
                           "camera_stop_per_hour",
                           "camera_stop_s",
                           "camera_gone_at",
                           "camera_gone_per_hour",
                           "camera_gone_s",
                           "camera_dropout",
                           "camera_latency_s",
                           "camera_latency_jitter_s",
                           "camera_late_probability",
                           "camera_late_s",
                           "to_board_drop",
                           "to_board_corrupt",
                           "to_host_drop",
                           "to_host_corrupt",
                           "reset_at",
                           "reset_per_hour",
                           "reset_cause",
                           "replug_at",
                           "replug_per_hour",
                           "replug_gap_s",
                           "jam_at",
                           "jam_per_hour",
                           "jam_channel",
                           "jam_s",
                           "push_at",
                           "push_per_hour",
                           "push_ns"});
    r.read(t, "battery_mah", path, f.battery_mah, 0.0, 1e6);
    r.read(t, "battery_cells", path, f.battery_cells, 1, 12);
    r.read(t, "battery_cell_ohm", path, f.battery_cell_ohm, 0.0, 10.0);
    r.read(t, "battery_soc", path, f.battery_soc, 0.01, 1.0);
    r.read(t, "board_ma", path, f.board_ma, 0.0, 10000.0);
    r.read(t, "board_on_pack", path, f.board_on_pack);
    r.read(t, "brownout_v", path, f.brownout_v, 0.0, 20.0);
    read_times(r, t, path, "camera_stop", f.camera_stop);
    r.read(t, "camera_stop_s", path, f.camera_stop_s, 0.0, kMaxTimeS);
    read_times(r, t, path, "camera_gone", f.camera_gone);
    r.read(t, "camera_gone_s", path, f.camera_gone_s, 0.0, kMaxTimeS);
    r.read(t, "camera_dropout", path, f.camera_dropout, 0.0, 1.0);
    r.read(t, "camera_latency_s", path, f.camera_latency_s, -1.0, 2.0);
    r.read(t, "camera_latency_jitter_s", path, f.camera_latency_jitter_s, 0.0, 0.5);
    r.read(t, "camera_late_probability", path, f.camera_late_probability, 0.0, 1.0);
    r.read(t, "camera_late_s", path, f.camera_late_s, 0.0, 5.0);
    r.read(t, "to_board_drop", path, f.to_board_drop, 0.0, 1.0);
    r.read(t, "to_board_corrupt", path, f.to_board_corrupt, 0.0, 1.0);
    r.read(t, "to_host_drop", path, f.to_host_drop, 0.0, 1.0);
    r.read(t, "to_host_corrupt", path, f.to_host_corrupt, 0.0, 1.0);
    read_times(r, t, path, "reset", f.reset);
    r.read(t, "reset_cause", path, f.reset_cause);
    if (f.reset_cause != "watchdog" && f.reset_cause != "external")
        r.fail(t.get("reset_cause"), TomlReader::join(path, "reset_cause"), "must be \"watchdog\" or \"external\"");
    read_times(r, t, path, "replug", f.replug);
    r.read(t, "replug_gap_s", path, f.replug_gap_s, 0.0, kMaxTimeS);
    read_times(r, t, path, "jam", f.jam);
    r.read(t, "jam_channel", path, f.jam_channel, 0, 8);
    r.read(t, "jam_s", path, f.jam_s, 0.0, kMaxTimeS);
    read_times(r, t, path, "push", f.push);
    r.read(t, "push_ns", path, f.push_ns, 0.0, 100.0);
}

void apply_sim_fault_overrides(const std::vector<std::string>& key_values, SimFaultsConfig& out) {
    for (const std::string& kv : key_values) {
        const std::string source = "--sim-fault " + kv;
        const size_t eq = kv.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
            throw ConfigError(source, 0, "", "expected KEY=VALUE (a key of [sim.faults])");
        const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
        TomlReader r(source);
        toml::table t;
        try {
            t = r.parse(key + " = " + value + "\n");
        } catch (const ConfigError&) {
            // A bare word (reset_cause=external) is a string.
            t = r.parse(key + " = \"" + value + "\"\n");
        }
        read_sim_faults(r, t, "sim.faults", out);
    }
}

}  // namespace gl::config
