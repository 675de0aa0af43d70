// gaitlab experiment: the paper's experiment pair (its Fig. 8), active back
// (config/session.toml) vs passive back (config/session-passive.toml: back genes frozen at 0),
// one full training session per arm and GA seed in DIR/active-seedN and DIR/passive-seedN,
// then DIR/comparison.html across the seeds. Resumable: a complete sub-session is skipped, an
// incomplete one is resumed with its journaled settings, a missing one is created (with the
// seed and --generations applied to the session text, as `gaitlab train` does).
//
// Robustness (the eight-legged seed's test): --payload-g 50,100 re-scores each arm's best gait
// (best over the seeds) with those payloads on the body (0 g, the baseline, is always added),
// --robustness-repeats times each, and records score, speed and energy per payload in
// DIR/robustness.csv, the console and comparison.html. With --gait G (repeatable) the given
// gaits are re-scored instead and no session is run.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "command.h"
#include "config/session_file.h"
#include "report/comparison.h"
#include "report/robustness.h"
#include "session/run_session.h"
#include "report/analysis.h"
#include "report/gnuplot.h"
#include "report/html.h"
#include "rig/arena_keeping.h"
#include "rig/rig.h"
#include "session/session_overrides.h"
#include "trainer/genes.h"
#include "trainer/plain_number.h"
#include "trainer/progress.h"
#include "trainer/session_dir.h"
#include "trainer/session_runner.h"

namespace {
namespace fs = std::filesystem;

struct ExperimentArgs {
    std::string out, active, passive;
    std::vector<unsigned long long> seeds{1, 2, 3};
    std::optional<int> generations;
    gl::rig::RigSpec rig;
    std::vector<double> payloads;
    int robustness_repeats = 3;
    std::vector<std::string> gaits;
    bool no_reports = false;
};

gl::trainer::SessionRunner* g_runner = nullptr;
volatile std::sig_atomic_t g_stop = 0;
extern "C" void gaitlab_experiment_on_sigint(int) {
    g_stop = 1;
    if (g_runner) g_runner->request_stop();
}

struct PayloadRig : gl::report::TrialRig {
    explicit PayloadRig(const gl::rig::RigSpec& spec) : rig(spec) {}
    gl::trainer::TrialRobot& robot() override { return rig.robot(); }
    gl::vision::PoseStream& poses() override { return rig.poses(); }
    gl::rig::Rig rig;
};

std::string source_file(const std::string& given, const char* name) {
    return given.empty() ? std::string(GAITLAB_SOURCE_DIR) + "/config/" + name : given;
}

// Runs (or resumes, or skips) one sub-session; false when it was stopped (SIGINT).
bool run_one(const ExperimentArgs& a, const std::string& arm, const std::string& file, unsigned long long seed,
             const std::string& dir) {
    using gl::session::SessionState;
    const SessionState state = gl::session::session_state(dir);
    if (state == SessionState::complete) {
        std::printf("%s: complete, skipped\n", dir.c_str());
        if (!fs::exists(dir + "/report.html") && !a.no_reports) gl::session::rebuild_outputs(dir);
        return true;
    }
    std::optional<gl::trainer::SessionDir> sd;
    if (state == SessionState::incomplete) {
        sd.emplace(gl::trainer::resume_session_dir(dir));
        if (a.generations && *a.generations != sd->config.ga.generations)
            std::printf("%s: journaled with %d generations; --generations %d does not change a started session\n",
                        dir.c_str(), sd->config.ga.generations, *a.generations);
        std::printf("%s: resuming (%s arm, seed %llu)\n", dir.c_str(), arm.c_str(), seed);
    } else {
        std::string text =
            gl::session::apply_session_overrides(gl::config::read_text_file(file), file, seed, a.generations);
        sd.emplace(gl::trainer::create_session_dir_from_text(dir, text, file));
        std::printf("%s: new session (%s arm, %s, seed %llu, %d generations)\n", dir.c_str(), arm.c_str(), file.c_str(),
                    seed, sd->config.ga.generations);
    }
    gl::rig::RigSpec spec = a.rig;
    spec.seed = static_cast<unsigned>(sd->config.ga.seed);
    spec.experimenter = spec.experimenter || sd->config.sim.experimenter;
    gl::rig::Rig rig(spec);
    std::printf("%s\n", rig.describe().c_str());
    std::fflush(stdout);
    gl::trainer::ConsoleProgress progress(stdout);
    gl::session::SessionRunOptions opt;
    opt.write_report = !a.no_reports;
    opt.on_runner = [](gl::trainer::SessionRunner* r) {
        g_runner = r;
        if (r && g_stop) r->request_stop();
    };
    auto keeper = gl::rig::make_arena_keeper(rig, sd->config, sd->journal, &progress, !spec.experimenter);
    opt.hooks = keeper.get();
    auto res = gl::session::run_session(*sd, rig.robot(), rig.poses(), progress, opt);
    const auto& sum = res.summary;
    std::printf(
        "%s: %s: %d gaits, %d valid trials; best gait %d, score %.6g; human interventions %d, homing walks "
        "%d, boundary ends %d\n",
        dir.c_str(), sum.complete ? "complete" : "stopped", sum.gaits, sum.valid_trials, sum.best_gait, sum.best_score,
        sum.hooks.interventions, sum.hooks.homing_walks, sum.hooks.boundary_ends);
    std::string st = rig.stats();
    if (!st.empty()) std::printf("%s\n", st.c_str());
    return sum.complete;
}

// The best scored gait of an arm over its seeds.
std::optional<gl::report::RobustnessGait> arm_best(const std::vector<gl::report::ArmSession>& sessions,
                                                   const std::string& arm) {
    std::optional<gl::report::RobustnessGait> best;
    double best_score = 0;
    for (const auto& s : sessions) {
        if (s.arm != arm || !fs::exists(gl::trainer::journal_path(s.dir))) continue;
        auto an = gl::report::analyse_session(gl::trainer::Journal::open(gl::trainer::journal_path(s.dir)));
        if (!an.best_gait) continue;
        const auto* g = an.find_gait(*an.best_gait);
        if (!best || g->score > best_score) {
            best_score = g->score;
            best = gl::report::RobustnessGait{
                arm + " best (seed " + std::to_string(s.seed) + ", gait " + std::to_string(g->gait.gait) + ")",
                g->gait.genes};
        }
    }
    return best;
}

gl::cli::CommandRegistrar reg("experiment", [](CLI::App& app) {
    auto a = std::make_shared<ExperimentArgs>();
    auto* sub = app.add_subcommand(
        "experiment",
        "Active vs passive back over several GA seeds (the paper's Fig. 8), resumable; payload robustness");
    sub->add_option("--out", a->out, "experiment directory (sub-sessions DIR/active-seedN, DIR/passive-seedN)")
        ->required();
    sub->add_option("--seeds", a->seeds, "GA seeds, comma separated")->delimiter(',')->capture_default_str();
    sub->add_option("--generations", a->generations, "override the number of generations of new sub-sessions");
    sub->add_option("--active", a->active, "session file of the active arm; default: config/session.toml");
    sub->add_option("--passive", a->passive, "session file of the passive arm; default: config/session-passive.toml");
    sub->add_option("--robot", a->rig.robot, "serial port of the board, 'auto', or 'sim'")->capture_default_str();
    sub->add_option("--camera", a->rig.camera, "/dev/videoN, index, video file, image pattern, or 'sim'")
        ->capture_default_str();
    sub->add_option("--robot-file", a->rig.robot_file, "robot description (TOML); default: built-in geometry");
    sub->add_option("--arena", a->rig.arena_file, "arena file (TOML); default: config/arena.toml");
    sub->add_option("--intrinsics", a->rig.intrinsics_file, "camera intrinsics (OpenCV YAML)");
    sub->add_option("--eeprom", a->rig.eeprom_file, "sim: EEPROM file of the emulated board");
    sub->add_flag("--realtime", a->rig.realtime, "sim: run the world in real time instead of virtual time");
    sub->add_flag("--experimenter", a->rig.experimenter,
                  "sim: the experimenter carries the robot back near the border (counted interventions)");
    sub->add_option("--payload-g", a->payloads,
                    "robustness: payloads in grams, comma separated (0 is always added): re-score each arm's best gait")
        ->delimiter(',');
    sub->add_option("--robustness-repeats", a->robustness_repeats, "robustness: trials per gait and payload")
        ->capture_default_str();
    sub->add_option(
        "--gait", a->gaits,
        "robustness only: re-score this gait (name or 12 numbers) instead of running sessions (repeatable)");
    sub->add_flag("--no-reports", a->no_reports, "do not write each sub-session's report.html");
    sub->callback([a] {
        if (a->seeds.empty()) throw std::invalid_argument("--seeds: give at least one seed");
        if (a->robustness_repeats < 1) throw std::invalid_argument("--robustness-repeats must be at least 1");
        for (double p : a->payloads)
            if (!(p >= 0)) throw std::invalid_argument("--payload-g: payloads must be >= 0 g");
        std::vector<gl::report::RobustnessGait> given;
        for (const auto& g : a->gaits) given.push_back({g, gl::trainer::parse_gene_string(g)});
        gl::report::find_gnuplot();  // the comparison needs it: fail before hours of trials
        fs::create_directories(a->out);

        const std::string active = source_file(a->active, "session.toml");
        const std::string passive = source_file(a->passive, "session-passive.toml");
        std::vector<gl::report::ArmSession> sessions;
        for (auto seed : a->seeds)
            for (const char* arm : {"active", "passive"})
                sessions.push_back(
                    {arm, seed, (fs::path(a->out) / (std::string(arm) + "-seed" + std::to_string(seed))).string()});

        std::signal(SIGINT, gaitlab_experiment_on_sigint);
        std::signal(SIGTERM, gaitlab_experiment_on_sigint);
        bool complete = true;
        if (given.empty()) {
            try {
                for (const auto& s : sessions) {
                    if (g_stop || !run_one(*a, s.arm, s.arm == "active" ? active : passive, s.seed, s.dir)) {
                        complete = false;
                        break;
                    }
                }
            } catch (...) {
                g_runner = nullptr;
                std::printf("comparison: %s\n", gl::report::write_comparison(sessions, a->out).c_str());
                throw;
            }
        }

        std::optional<gl::report::RobustnessResult> robust;
        if (complete && !g_stop && (!a->payloads.empty() || !given.empty())) {
            std::vector<double> payloads{0};
            for (double p : a->payloads)
                if (std::find(payloads.begin(), payloads.end(), p) == payloads.end()) payloads.push_back(p);
            std::vector<gl::report::RobustnessGait> gaits = given;
            if (gaits.empty())
                for (const char* arm : {"active", "passive"})
                    if (auto b = arm_best(sessions, arm)) gaits.push_back(*b);
            // Trial and fitness settings: the active arm's first journal, else its session file.
            gl::config::SessionConfig cfg = gl::config::load_session_file(active);
            if (fs::exists(gl::trainer::journal_path(sessions.front().dir)))
                cfg = gl::trainer::resume_session_dir(sessions.front().dir).config;
            if (gaits.empty()) {
                std::printf("robustness: no scored gait to re-score\n");
            } else {
                gl::rig::RigSpec base = a->rig;
                base.seed = static_cast<unsigned>(a->seeds.front());
                gl::report::RigFactory make = [base](double payload) {
                    gl::rig::RigSpec spec = base;
                    spec.payload_g = payload;
                    auto w = std::make_unique<PayloadRig>(spec);
                    std::printf("robustness: payload %s g: %s\n", gl::trainer::plain_number(payload).c_str(),
                                w->rig.describe().c_str());
                    return w;
                };
                robust = gl::report::run_robustness(gaits, payloads, a->robustness_repeats, cfg, make, stdout);
                const std::string csv = (fs::path(a->out) / "robustness.csv").string();
                gl::report::write_file_atomic(csv, gl::report::robustness_csv(*robust));
                std::printf("%s", gl::report::robustness_text(*robust).c_str());
                std::printf("robustness: %s\n", csv.c_str());
            }
        }
        std::printf("comparison: %s\n",
                    gl::report::write_comparison(sessions, a->out, robust ? &*robust : nullptr).c_str());
        if (!complete) {
            std::printf("experiment stopped: run the same command again to resume\n");
            throw gl::cli::Exit{3};
        }
    });
});
}  // namespace
