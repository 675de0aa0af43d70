// gaitlab fitness --track FILE.csv --energy-mj E [--session FILE.toml]
// Scores one recorded trial with spec §5's fitness and prints one JSON object
// {d_mm, v_mm_s, lpath_mm, duration_s, w_mj, score} on stdout. The fitness settings (exponents,
// de-noising, tracking-loss limits) come from the session file when given, else the defaults.
#include <memory>
#include <nlohmann/json.hpp>
#include <iostream>
#include "command.h"
#include "config/session_file.h"
#include "trainer/fitness.h"
#include "trainer/track.h"

namespace {

struct FitnessArgs {
    std::string track;
    double energy_mj = 0;
    std::string session;
};

gl::cli::CommandRegistrar reg("fitness", [](CLI::App& app) {
    auto args = std::make_shared<FitnessArgs>();
    auto* sub =
        app.add_subcommand("fitness", "score a recorded track (CSV t_s,x_mm,y_mm[,valid]) with the trial energy");
    sub->add_option("--track", args->track, "track CSV with header t_s,x_mm,y_mm and optional valid")->required();
    sub->add_option("--energy-mj", args->energy_mj, "energy W of the trial in mJ (> 0)")->required();
    sub->add_option("--session", args->session, "session file whose [fitness] settings to use");
    sub->callback([args] {
        gl::config::FitnessConfig cfg;
        if (!args->session.empty()) cfg = gl::config::load_session_file(args->session).fitness;
        const gl::trainer::Track track = gl::trainer::read_track_csv(args->track);
        const gl::trainer::TrackMetrics m = gl::trainer::measure_track(track, cfg);
        if (!m.valid) throw std::runtime_error(args->track + ": track cannot be scored: " + m.reason);
        double score = 0;
        try {
            score = gl::trainer::fitness_score(m, args->energy_mj, cfg);
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error(std::string("--energy-mj: ") + e.what());
        }
        nlohmann::ordered_json j;
        j["d_mm"] = m.d_mm;
        j["v_mm_s"] = m.v_mm_s;
        j["lpath_mm"] = m.lpath_mm;
        j["duration_s"] = m.duration_s;
        j["w_mj"] = args->energy_mj;
        j["score"] = score;
        std::cout << j.dump() << "\n";
    });
});

}  // namespace
