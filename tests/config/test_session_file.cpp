#include <doctest/doctest.h>
#include <string>
#include "config/config_error.h"
#include "config/named_gaits.h"
#include "config/session_file.h"
#include "config/sim_faults_file.h"

using namespace gl::config;

namespace {
// Loads text expected to fail; returns the error.
ConfigError load_bad(const std::string& text) {
    try {
        load_session_text(text, "bad.toml");
    } catch (const ConfigError& e) {
        return e;
    }
    FAIL("session text was accepted: " << text);
    return ConfigError("", 0, "", "");
}
}  // namespace

TEST_CASE("default session reproduces the paper") {
    SessionConfig c;
    CHECK(c.ga.generations == 15);
    CHECK(c.ga.archive_size == 6);
    CHECK(c.ga.initial_gaits.size() == 6);
    CHECK(c.ga.first_random == 4);
    CHECK(c.ga.random_per_generation == 2);
    CHECK(c.ga.mutation_per_generation == 4);
    CHECK(c.ga.pairing_per_generation == 4);
    CHECK(c.ga.rho == 0.2);
    CHECK(c.trial.repeats == 3);
    CHECK(c.trial.cycles == 7);
    CHECK(c.fitness.kv == 2);
    CHECK(c.fitness.kd == 1);
    CHECK(c.fitness.kw == 1);
    CHECK(c.space.lower[kT] == 300);
    CHECK(c.space.upper[kT] == 2000);
    CHECK(c.space.lower[kPsi3] == 0.15);
    CHECK(c.space.upper[kPsi3] == 0.95);
    CHECK(c.space.lower[kPsiB] == 0);
    CHECK(c.space.upper[kL] == 50);
    for (const auto& name : c.ga.initial_gaits) CHECK(find_named_gait(name) != nullptr);
}

TEST_CASE("config/session.toml spells out exactly the defaults") {
    SessionConfig f = load_session_file(GAITLAB_SOURCE_DIR "/config/session.toml");
    SessionConfig d;
    CHECK(f.name == "active-back");
    CHECK(f.ga.generations == d.ga.generations);
    CHECK(f.ga.initial_gaits == d.ga.initial_gaits);
    CHECK(f.ga.mutation_probability == d.ga.mutation_probability);
    CHECK(f.ga.seed == d.ga.seed);
    CHECK(f.space.lower == d.space.lower);
    CHECK(f.space.upper == d.space.upper);
    for (auto& fr : f.space.frozen) CHECK_FALSE(fr.has_value());
    CHECK(f.trial.non_motion_threshold_mm == d.trial.non_motion_threshold_mm);
    CHECK(f.trial.max_retries == d.trial.max_retries);
    CHECK(f.fitness.path_step_mm == d.fitness.path_step_mm);
    CHECK(f.fitness.max_gap_s == d.fitness.max_gap_s);
}

TEST_CASE("passive-back session freezes the back genes") {
    SessionConfig p = load_session_file(GAITLAB_SOURCE_DIR "/config/session-passive.toml");
    REQUIRE(p.space.frozen[kPhiB].has_value());
    REQUIRE(p.space.frozen[kPsiB].has_value());
    CHECK(*p.space.frozen[kPsiB] == 0);
    CHECK_FALSE(p.space.frozen[kT].has_value());
}

TEST_CASE("session overrides are read") {
    auto c = load_session_text(R"(
[ga]
generations = 3
seed = 42
rho = 0.1
initial_gaits = ["trot"]
[bounds]
T_ms = [400, 900]
[trial]
repeats = 2
alternate_direction = false
[fitness]
kv = 1.5
)",
                               "x.toml");
    CHECK(c.ga.generations == 3);
    CHECK(c.ga.seed == 42);
    CHECK(c.ga.rho == 0.1);
    CHECK(c.ga.initial_gaits == std::vector<std::string>{"trot"});
    CHECK(c.space.lower[kT] == 400);
    CHECK(c.space.upper[kT] == 900);
    CHECK(c.trial.repeats == 2);
    CHECK_FALSE(c.trial.alternate_direction);
    CHECK(c.fitness.kv == 1.5);
    CHECK(c.trial.cycles == 7);  // untouched default
}

TEST_CASE("bad session files are rejected with file, line and key") {
    auto e = load_bad("[ga]\ngenerations = 15\nmutaton_probability = 0.5\n");
    CHECK(e.key() == "ga.mutaton_probability");
    CHECK(e.line() == 3);
    CHECK(e.file() == "bad.toml");
    CHECK(std::string(e.what()).find("bad.toml:3") != std::string::npos);

    e = load_bad("[ga]\nrho = 1.5\n");
    CHECK(e.key() == "ga.rho");
    CHECK(e.line() == 2);

    e = load_bad("[ga]\ngenerations = \"many\"\n");
    CHECK(e.key() == "ga.generations");

    e = load_bad("\n\n[trial]\nrepeats = 2.5\n");
    CHECK(e.key() == "trial.repeats");
    CHECK(e.line() == 4);

    e = load_bad("[bounds]\nT_ms = [900, 400]\n");
    CHECK(e.key() == "bounds.T_ms");
    CHECK(e.line() == 2);

    e = load_bad("[bounds]\nT_ms = [50, 400]\n");  // below the firmware's validity range
    CHECK(e.key() == "bounds.T_ms");

    e = load_bad("[bounds]\npsi9 = [0, 1]\n");
    CHECK(e.key() == "bounds.psi9");

    e = load_bad("[frozen]\nphib = 1.0\n");  // a phase is in [0, 1)
    CHECK(e.key() == "frozen.phib");

    e = load_bad("[ga]\ninitial_gaits = [\"walk\", \"moonwalk\"]\n");
    CHECK(e.key() == "ga.initial_gaits");
    CHECK(std::string(e.what()).find("moonwalk") != std::string::npos);

    e = load_bad("[fitness]\nmedian_window = 4\n");
    CHECK(e.key() == "fitness.median_window");

    e = load_bad("[ga]\nseed = -1\n");
    CHECK(e.key() == "ga.seed");

    e = load_bad("colour = \"red\"\n");
    CHECK(e.key() == "colour");

    e = load_bad("[ga]\nrho = \n");  // syntax error: line named, no key
    CHECK(e.line() == 2);
    CHECK(std::string(e.what()).find("syntax") != std::string::npos);
}

TEST_CASE("missing session file names the path") {
    CHECK_THROWS_WITH_AS(load_session_file("/nonexistent/s.toml"), doctest::Contains("/nonexistent/s.toml"),
                         std::runtime_error);
}

TEST_CASE("session file: the boundary margin in [trial] and the sim's experimenter in [sim]") {
    const auto d = load_session_text("", "empty.toml");
    CHECK(d.trial.boundary_margin_mm == 110);
    CHECK_FALSE(d.sim.experimenter);
    const auto c = load_session_text("[trial]\nboundary_margin_mm = 80\n[sim]\nexperimenter = true\n", "s.toml");
    CHECK(c.trial.boundary_margin_mm == 80);
    CHECK(c.sim.experimenter);
    CHECK(load_session_file(std::string(GAITLAB_SOURCE_DIR) + "/config/session.toml").trial.boundary_margin_mm == 110);
    CHECK(std::string(load_bad("[trial]\nboundary_margin_mm = -1\n").what()).find("trial.boundary_margin_mm") !=
          std::string::npos);
    CHECK(std::string(load_bad("[sim]\nexperimenter = 1\n").what()).find("sim.experimenter") != std::string::npos);
    CHECK(std::string(load_bad("[sim]\nexperimentor = true\n").what()).find("experimentor") != std::string::npos);
}

TEST_CASE("[sim.faults]: defaults are no faults, every key is read") {
    const SimFaultsConfig d;
    CHECK(d.battery_mah == 0);
    CHECK(d.camera_stop.at_s.empty());
    CHECK(d.camera_stop.per_hour == 0);
    CHECK(d.to_host_corrupt == 0);
    CHECK(d.reset.at_s.empty());
    CHECK(d.push.per_hour == 0);
    const SessionConfig c = load_session_text(
        "[sim.faults]\n"
        "battery_mah = 900\nbattery_cells = 5\nbattery_cell_ohm = 0.02\nbattery_soc = 0.8\nboard_ma = 40\n"
        "board_on_pack = true\nbrownout_v = 4.3\n"
        "camera_stop_at = [60, 120.5]\ncamera_stop_per_hour = 2\ncamera_stop_s = 3\n"
        "camera_gone_at = 30\ncamera_gone_s = 2\ncamera_dropout = 0.01\n"
        "to_board_drop = 0.001\nto_board_corrupt = 0.002\nto_host_drop = 0.003\nto_host_corrupt = 0.004\n"
        "reset_at = [100]\nreset_per_hour = 1\nreset_cause = \"external\"\n"
        "replug_at = [200]\nreplug_gap_s = 4\njam_at = 300\njam_channel = 5\njam_s = 60\n"
        "push_at = [400, 500]\npush_per_hour = 0.5\npush_ns = 0.6\n",
        "f.toml");
    const SimFaultsConfig& f = c.sim_faults;
    CHECK(f.battery_mah == 900);
    CHECK(f.battery_cells == 5);
    CHECK(f.battery_cell_ohm == 0.02);
    CHECK(f.battery_soc == 0.8);
    CHECK(f.board_ma == 40);
    CHECK(f.board_on_pack);
    CHECK(f.brownout_v == 4.3);
    CHECK(f.camera_stop.at_s == std::vector<double>{60, 120.5});
    CHECK(f.camera_stop.per_hour == 2);
    CHECK(f.camera_stop_s == 3);
    CHECK(f.camera_gone.at_s == std::vector<double>{30});
    CHECK(f.camera_gone_s == 2);
    CHECK(f.camera_dropout == 0.01);
    CHECK(f.to_board_drop == 0.001);
    CHECK(f.to_board_corrupt == 0.002);
    CHECK(f.to_host_drop == 0.003);
    CHECK(f.to_host_corrupt == 0.004);
    CHECK(f.reset.at_s == std::vector<double>{100});
    CHECK(f.reset.per_hour == 1);
    CHECK(f.reset_cause == "external");
    CHECK(f.replug.at_s == std::vector<double>{200});
    CHECK(f.replug_gap_s == 4);
    CHECK(f.jam.at_s == std::vector<double>{300});
    CHECK(f.jam_channel == 5);
    CHECK(f.jam_s == 60);
    CHECK(f.push.at_s == std::vector<double>{400, 500});
    CHECK(f.push.per_hour == 0.5);
    CHECK(f.push_ns == 0.6);
}

TEST_CASE("[sim.faults]: bad keys and values are rejected with file, line and key") {
    auto e = load_bad("[sim.faults]\nbattery_mah = 900\nbatery_cells = 4\n");
    CHECK(e.key() == "sim.faults.batery_cells");
    CHECK(e.line() == 3);
    e = load_bad("[sim]\nfault = 1\n");
    CHECK(e.key() == "sim.fault");
    e = load_bad("[sim.faults]\nto_host_corrupt = 1.5\n");
    CHECK(e.key() == "sim.faults.to_host_corrupt");
    CHECK(e.line() == 2);
    e = load_bad("[sim.faults]\nreset_at = [10, -1]\n");
    CHECK(e.key() == "sim.faults.reset_at[1]");
    e = load_bad("[sim.faults]\npush_at = \"soon\"\n");
    CHECK(e.key() == "sim.faults.push_at");
    e = load_bad("[sim.faults]\nreset_cause = \"brown_out\"\n");
    CHECK(e.key() == "sim.faults.reset_cause");
    e = load_bad("[sim.faults]\njam_channel = 9\n");
    CHECK(e.key() == "sim.faults.jam_channel");
    e = load_bad("[sim.faults]\ncamera_stop_per_hour = -2\n");
    CHECK(e.key() == "sim.faults.camera_stop_per_hour");
    e = load_bad("[sim]\nfaults = 3\n");
    CHECK(e.key() == "sim.faults");
}

TEST_CASE("--sim-fault KEY=VALUE overrides [sim.faults] keys, errors name the option") {
    SimFaultsConfig f = load_session_text("[sim.faults]\nbattery_mah = 900\npush_at = [10]\n", "f.toml").sim_faults;
    apply_sim_fault_overrides({"battery_mah=1200", "reset_cause=external", "camera_stop_at=[5, 6]", "push_at=20"}, f);
    CHECK(f.battery_mah == 1200);
    CHECK(f.reset_cause == "external");
    CHECK(f.camera_stop.at_s == std::vector<double>{5, 6});
    CHECK(f.push.at_s == std::vector<double>{20});
    try {
        apply_sim_fault_overrides({"to_host_drop=2"}, f);
        FAIL("accepted");
    } catch (const ConfigError& e) {
        CHECK(e.key() == "sim.faults.to_host_drop");
        CHECK(std::string(e.what()).find("--sim-fault to_host_drop=2") != std::string::npos);
    }
    CHECK_THROWS_AS(apply_sim_fault_overrides({"colour=red"}, f), ConfigError);
    CHECK_THROWS_AS(apply_sim_fault_overrides({"battery_mah"}, f), ConfigError);
    CHECK_THROWS_AS(apply_sim_fault_overrides({"reset_cause=brown_out"}, f), ConfigError);
}
