// gaitlab train: an unattended GA session (spec §6-7) against a board + webcam or the sim world.
// Every trial is journaled (DIR/journal.sqlite) as it completes; --resume DIR continues a
// killed session exactly where it stopped, with the rig it was started with (the robot,
// arena and intrinsics files, the board: rig/rig_setup.h); faults pause the session
// (trainer/fault_supervisor.h), DIR/status.json says what it does, `gaitlab pause DIR` and
// friends act on it (cmd_pause.cpp); DIR/trials.csv and DIR/report.html are written at
// the end (and can be rebuilt from the journal with `gaitlab report DIR`).
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "command.h"
#include "rig_options.h"
#include "config/config_error.h"
#include "config/session_file.h"
#include "config/sim_faults_file.h"
#include "session/run_session.h"
#include "rig/arena_keeping.h"
#include "rig/rig.h"
#include "rig/rig_setup.h"
#include "session/session_overrides.h"
#include "trainer/progress.h"
#include "trainer/session_dir.h"
#include "trainer/session_runner.h"

namespace {
struct TrainArgs {
    std::string config, out, resume;
    gl::rig::RigSpec rig;
    std::optional<unsigned long long> seed;
    std::optional<int> generations;
    bool no_report = false;
    bool experimenter = false;
    std::vector<std::string> sim_faults;  // --sim-fault KEY=VALUE
};

gl::trainer::SessionRunner* g_runner = nullptr;
extern "C" void on_sigint(int) {
    if (g_runner) g_runner->request_stop();
}

gl::cli::CommandRegistrar reg("train", [](CLI::App& app) {
    auto a = std::make_shared<TrainArgs>();
    auto* sub = app.add_subcommand("train", "Run an unattended GA training session (journaled, resumable)");
    sub->add_option("--config", a->config, "session file (TOML); default: config/session.toml (the paper's settings)");
    sub->add_option("--out", a->out, "session directory to create");
    sub->add_option("--resume", a->resume, "continue the killed or stopped session in this directory");
    sub->add_option("--seed", a->seed, "override the session's GA seed (also seeds the sim)");
    sub->add_option("--generations", a->generations, "override the number of generations");
    sub->add_flag("--no-report", a->no_report, "do not write report.html at the end");
    sub->add_flag("--experimenter", a->experimenter,
                  "sim: the experimenter carries the robot back near the border (each carry a counted "
                  "intervention) instead of the robot walking itself back; also [sim] experimenter = true");
    sub->add_option("--sim-fault", a->sim_faults,
                    "sim: a fault to inject, KEY=VALUE of the session file's [sim.faults] table (repeatable, "
                    "overrides the table; docs/simworld.md)");
    gl::cli::add_rig_options(sub, a->rig);
    sub->callback([a, sub] {
        if (a->out.empty() == a->resume.empty())
            throw std::invalid_argument("give exactly one of --out DIR (new session) or --resume DIR");
        if (!a->sim_faults.empty()) {  // checked before anything is written
            if (a->rig.robot != "sim")
                throw std::invalid_argument("--sim-fault needs --robot sim (a real robot brings its own faults)");
            gl::config::SimFaultsConfig check;
            gl::config::apply_sim_fault_overrides(a->sim_faults, check);
        }
        std::optional<gl::trainer::SessionDir> sd;
        std::optional<nlohmann::json> journaled_setup;
        if (!a->resume.empty()) {
            if (a->seed || a->generations || !a->config.empty())
                throw std::invalid_argument(
                    "--resume continues with the journaled settings: drop --config/--seed/--generations");
            sd.emplace(gl::trainer::resume_session_dir(a->resume));
            // The rig as journaled, for every option the command line does not give again.
            if (auto setup = gl::rig::last_setup(sd->journal)) {
                std::set<std::string> given;
                for (const char* o :
                     {"robot", "camera", "robot-file", "arena", "intrinsics", "eeprom", "payload-g", "realtime"})
                    if (sub->count(std::string("--") + o) > 0) given.insert(o);
                a->rig = gl::rig::restore_spec(*setup, a->rig, given);
                if (a->sim_faults.empty() && setup->contains("sim_fault_args"))
                    a->sim_faults = (*setup)["sim_fault_args"].get<std::vector<std::string>>();
                journaled_setup = setup;
            }
        } else {
            if (std::filesystem::exists(gl::trainer::journal_path(a->out)))
                throw std::invalid_argument(a->out + " already holds a session: use --resume " + a->out +
                                            " or another --out");
            std::string file = a->config.empty() ? std::string(GAITLAB_SOURCE_DIR) + "/config/session.toml" : a->config;
            std::string text =
                gl::session::apply_session_overrides(gl::config::read_text_file(file), file, a->seed, a->generations);
            sd.emplace(gl::trainer::create_session_dir_from_text(a->out, text, file));
        }
        a->rig.seed = static_cast<unsigned>(sd->config.ga.seed);
        a->rig.experimenter = a->experimenter || sd->config.sim.experimenter;
        a->rig.sim_faults = sd->config.sim_faults;
        gl::config::apply_sim_fault_overrides(a->sim_faults, a->rig.sim_faults);
        std::printf("session %s: %d generations, seed %llu\n", sd->dir.c_str(), sd->config.ga.generations,
                    static_cast<unsigned long long>(sd->config.ga.seed));
        gl::rig::Rig rig(a->rig);
        std::printf("%s\n", rig.describe().c_str());
        nlohmann::json setup = gl::rig::setup_json(a->rig, rig.probe().board_identity());
        setup["sim_fault_args"] = a->sim_faults;
        if (journaled_setup) {
            std::vector<std::string> changes = gl::rig::setup_changes(*journaled_setup, setup);
            for (const auto& c : changes) std::printf("warning: %s\n", c.c_str());
            if (!changes.empty())
                sd->journal.commit_event(
                    {0, "", "setup_changed", changes.front(), nlohmann::json{{"changes", changes}}.dump(), 0});
        }
        std::printf("status: %s/status.json (gaitlab pause|resume-paused|stop %s)\n", sd->dir.c_str(), sd->dir.c_str());
        std::fflush(stdout);

        gl::trainer::ConsoleProgress progress(stdout);
        gl::session::SessionRunOptions ro;
        ro.write_report = !a->no_report;
        ro.clock = &rig.clock();
        ro.probe = &rig.probe();
        ro.setup_json = setup.dump();
        if (rig.is_sim()) {
            // The sim world's operator: told of a battery pause, puts in a fresh pack (a human
            // intervention, journaled as one).
            gl::trainer::Journal* j = &sd->journal;
            gl::rig::Rig* r = &rig;
            ro.on_event = [r, j](const gl::trainer::JournalEvent& e) {
                if (e.kind != "pause" || nlohmann::json::parse(e.detail_json).value("condition", "") != "battery")
                    return;
                r->sim_swap_battery();
                j->commit_event({0, "", "intervention", "battery swapped (the sim world's operator)",
                                 R"({"what":"battery_swap","by":"sim"})", 0});
            };
        }
        auto keeper = gl::rig::make_arena_keeper(rig, sd->config, sd->journal, &progress, !a->rig.experimenter);
        ro.hooks = keeper.get();
        ro.rescue = &rig.assistance();
        ro.on_runner = [](gl::trainer::SessionRunner* r) {
            g_runner = r;
            std::signal(SIGINT, on_sigint);
            std::signal(SIGTERM, on_sigint);
        };
        gl::session::SessionRunResult res = gl::session::run_session(*sd, rig.robot(), rig.poses(), progress, ro);
        g_runner = nullptr;
        const gl::trainer::SessionSummary& sum = res.summary;
        std::printf("%s: %d gaits, %d valid trials (%d attempts this run); best gait %d, score %.6g\n",
                    sum.complete ? "session complete" : "session stopped (resume with --resume)", sum.gaits,
                    sum.valid_trials, sum.attempts_this_run, sum.best_gait, sum.best_score);
        const gl::trainer::HookCounts& hc = sum.hooks;
        std::printf(
            "human interventions: %d%s (%d for falls); homing: %d walks (%d failed), %.1f s and %.0f mJ; %d probe walks, %d gait "
            "probes; boundary ends: %d (%d of trials planned to fit; %d trials had no spot that fits)\n",
            hc.interventions, a->rig.experimenter ? " (the sim's experimenter)" : "", hc.falls, hc.homing_walks,
            hc.homing_failures, hc.homing_s, hc.homing_mj, hc.probes, hc.gait_probes, hc.boundary_ends,
            hc.boundary_ends_planned, hc.unplanned);
        std::string st = rig.stats();
        if (!st.empty()) std::printf("%s\n", st.c_str());
        std::printf("journal: %s\ntrials:  %s\n", sd->journal.path().c_str(), res.csv_path.c_str());
        if (!res.report_path.empty()) std::printf("report:  %s\n", res.report_path.c_str());
        if (!sum.complete) throw gl::cli::Exit{3};
    });
});
}  // namespace
