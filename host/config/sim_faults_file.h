// Reading the `[sim.faults]` table (sim_faults_config.h) and the `--sim-fault KEY=VALUE`
// overrides of the command line, with errors naming file (or option), line and key.
#pragma once
#include <string>
#include <vector>

#include "config/sim_faults_config.h"
#include "config/toml_reader.h"

namespace gl::config {

// The keys of the table at `path` (e.g. "sim.faults") into out; unknown keys, wrong types and
// out-of-range values are ConfigError.
void read_sim_faults(const TomlReader& r, const toml::table& t, const std::string& path, SimFaultsConfig& out);

// Each "KEY=VALUE" read as that key of [sim.faults] (VALUE in TOML: 0.5, [10, 20], true;
// a bare word such as external is taken as a string). ConfigError names the option.
void apply_sim_fault_overrides(const std::vector<std::string>& key_values, SimFaultsConfig& out);

}  // namespace gl::config
