// gaitlab train: an unattended GA session (spec §6-7) against a board + webcam or the sim world.
// Every trial is journaled (DIR/journal.sqlite) as it completes; --resume DIR continues a
// killed session exactly where it stopped (a killed lock-step sim session by replay: see
// killed_lockstep_sim), with the rig it was started with (the robot,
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

// Resuming a killed sim session by replay. The lock-step sim world is a function of the seed and
// of what the host did, but its state at the kill (the robot's pose, the pack, the board, every
// noise stream) is not in the journal, so a session continued in a fresh world would measure
// its remaining trials from another state. A lock-step sim session whose last run was killed
// (its last session_start has no session_end) is therefore run again from its start, in a new
// journal; the killed run's journal is kept as DIR/journal.killed.sqlite until the replay has
// reproduced each of its trials. A stopped or failed sim session, and a real robot's, resume
// where they stopped.
bool killed_lockstep_sim(const gl::trainer::Journal& j, const gl::rig::RigSpec& rig) {
    if (rig.robot != "sim" || rig.realtime) return false;
    const auto starts = j.events("session_start"), ends = j.events("session_end");
    return !starts.empty() && (ends.empty() || ends.back().id < starts.back().id);
}

std::string killed_journal_path(const std::string& dir) {
    return (std::filesystem::path(dir) / "journal.killed.sqlite").string();
}

// Moves the killed run's journal aside (its WAL, already checkpointed by the close, too) and
// opens a new one with the same session text.
void start_replay(std::optional<gl::trainer::SessionDir>& sd) {
    namespace fs = std::filesystem;
    const std::string dir = sd->dir, text = sd->journal.session_text(), source = sd->journal.session_source();
    sd.reset();
    const std::string jp = gl::trainer::journal_path(dir), kept = killed_journal_path(dir);
    for (const char* ext : {"", "-wal", "-shm"}) {
        fs::remove(kept + ext);
        if (fs::exists(jp + ext)) fs::rename(jp + ext, kept + ext);
    }
    fs::remove(gl::trainer::trials_csv_path(dir));
    sd.emplace(gl::trainer::create_session_dir_from_text(dir, text, source));
}

// The first trial of `before` the replay did not reproduce (its index), or -1. Wall times aside.
long first_difference(const std::vector<gl::trainer::JournalTrial>& before,
                      const std::vector<gl::trainer::JournalTrial>& after) {
    for (size_t i = 0; i < before.size(); ++i) {
        if (i >= after.size()) return static_cast<long>(i);
        const auto &a = before[i], &b = after[i];
        const bool same = a.label.generation == b.label.generation && a.label.gait == b.label.gait &&
                          a.label.repeat == b.label.repeat && a.valid == b.valid && a.reason == b.reason &&
                          a.d_mm == b.d_mm && a.v_mm_s == b.v_mm_s && a.lpath_mm == b.lpath_mm && a.w_mj == b.w_mj &&
                          a.score == b.score && a.end_reason == b.end_reason && a.telemetry == b.telemetry;
        if (!same) return static_cast<long>(i);
    }
    return -1;
}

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
        std::optional<std::vector<gl::trainer::JournalTrial>> replayed;  // the killed run's trials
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
            if (killed_lockstep_sim(sd->journal, a->rig)) {
                replayed = sd->journal.trials();
                start_replay(sd);
                std::printf(
                    "resume: the sim session was killed; replaying it from its start in lock-step time "
                    "(%zu journaled trials to reproduce; the killed run's journal: %s)\n",
                    replayed->size(), killed_journal_path(sd->dir).c_str());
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
        if (replayed) {
            const long diff = first_difference(*replayed, sd->journal.trials());
            if (diff < 0) {
                std::printf("replay: the killed run's %zu trials were reproduced exactly\n", replayed->size());
                for (const char* ext : {"", "-wal", "-shm"})
                    std::filesystem::remove(killed_journal_path(sd->dir) + ext);
            } else {
                std::printf("warning: the replay differs from the killed run at its trial %ld (kept in %s)\n", diff + 1,
                            killed_journal_path(sd->dir).c_str());
            }
        }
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
