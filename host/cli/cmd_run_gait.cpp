// gaitlab run-gait: play one gait N times (spec §6 trials) and print one JSON object per repeat
// with the keys of `gaitlab fitness` plus valid and reason.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "config/session_file.h"
#include "rig_options.h"
#include "rig/rig.h"
#include "trainer/genes.h"
#include "trainer/trial_runner.h"

namespace {
struct RunGaitArgs {
    std::string gait, config;
    int repeats = 3;
    bool alternate = true;
    gl::rig::RigSpec rig;
};

gl::cli::CommandRegistrar reg("run-gait", [](CLI::App& app) {
    auto a = std::make_shared<RunGaitArgs>();
    auto* sub = app.add_subcommand("run-gait", "Play one gait N times and print its scores (one JSON line per repeat)");
    sub->add_option("--gait", a->gait,
                    "12 genes T_ms,phi1,psi1,phi2,psi2,phi3,psi3,phi4,psi4,phib,psib,L_mm or a name "
                    "(walk, rack, amble, canter, trot, gallop, paper-active, paper-passive)")
        ->required();
    sub->add_option("--repeats", a->repeats, "trials to run")->capture_default_str()->check(CLI::Range(1, 1000));
    sub->add_option("--config", a->config, "session file for the trial and fitness settings (default: the paper's)");
    sub->add_flag("!--no-alternate", a->alternate, "walk forward every time instead of alternating direction");
    gl::cli::add_rig_options(sub, a->rig);
    sub->callback([a] {
        gl::trainer::Genes genes = gl::trainer::parse_gene_string(a->gait);
        gl::config::SessionConfig cfg =
            a->config.empty() ? gl::config::SessionConfig{} : gl::config::load_session_file(a->config);
        gl::rig::Rig rig(a->rig);
        std::fprintf(stderr, "%s\n", rig.describe().c_str());
        gl::trainer::TrialRunner runner(cfg.trial, cfg.fitness, rig.robot(), rig.poses());
        int valid = 0;
        for (int r = 1; r <= a->repeats; ++r) {
            gl::trainer::TrialLabel label;
            label.generation = 0;
            label.gait = 0;
            label.repeat = r;
            label.attempt = 1;
            label.direction = (a->alternate && r % 2 == 0) ? -1 : 1;
            gl::trainer::TrialRecord rec = runner.run(genes, label);
            nlohmann::ordered_json j;
            j["repeat"] = r;
            j["direction"] = label.direction;
            j["d_mm"] = rec.metrics.d_mm;
            j["v_mm_s"] = rec.metrics.v_mm_s;
            j["lpath_mm"] = rec.metrics.lpath_mm;
            j["duration_s"] = rec.metrics.duration_s;
            j["w_mj"] = rec.w_mj;
            j["score"] = rec.valid ? rec.score : 0.0;
            j["valid"] = rec.valid;
            j["reason"] = rec.reason;
            std::cout << j.dump() << std::endl;
            valid += rec.valid;
        }
        std::string st = rig.stats();
        if (!st.empty()) std::fprintf(stderr, "%s\n", st.c_str());
        if (valid == 0) throw gl::cli::Exit{3};
    });
});
}  // namespace
