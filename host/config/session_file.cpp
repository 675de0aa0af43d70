#include "config/session_file.h"
#include <fstream>
#include <sstream>
#include "config/named_gaits.h"
#include "config/sim_faults_file.h"
#include "config/toml_reader.h"

namespace gl::config {
namespace {

// spec §3 validity limits: bounds and frozen values must stay inside what the firmware accepts.
struct Range {
    double lo, hi;
};
Range validity(std::size_t gene) {
    if (gene == kT) return {100, 5000};
    if (gene == kL) return {0, 60};
    return {0, 1};
}

void read_bounds(const TomlReader& r, const toml::table& t, SearchSpace& s) {
    for (auto&& [k, v] : t) {
        const std::string key = "bounds." + std::string(k.str());
        auto gi = gene_index(k.str());
        if (!gi) r.fail(&v, key, "unknown gene (expected T_ms, phi1..phi4, psi1..psi4, phib, psib, L_mm)");
        const toml::array* a = v.as_array();
        if (!a || a->size() != 2) r.fail(&v, key, "must be [lower, upper]");
        double lo = r.number((*a)[0], key), hi = r.number((*a)[1], key);
        Range lim = validity(*gi);
        if (lo > hi) r.fail(&v, key, "lower bound above upper bound");
        if (lo < lim.lo || hi > lim.hi)
            r.fail(&v, key,
                   "bounds must lie within the validity range [" + std::to_string(lim.lo) + ", " +
                       std::to_string(lim.hi) + "]");
        s.lower[*gi] = lo;
        s.upper[*gi] = hi;
    }
}

void read_frozen(const TomlReader& r, const toml::table& t, SearchSpace& s) {
    for (auto&& [k, v] : t) {
        const std::string key = "frozen." + std::string(k.str());
        auto gi = gene_index(k.str());
        if (!gi) r.fail(&v, key, "unknown gene (expected T_ms, phi1..phi4, psi1..psi4, phib, psib, L_mm)");
        double x = r.number(v, key);
        Range lim = validity(*gi);
        bool ok = is_phase(*gi) ? (x >= 0 && x < 1) : (x >= lim.lo && x <= lim.hi);
        if (!ok) r.fail(&v, key, "frozen value outside the validity range");
        s.frozen[*gi] = x;
    }
}

void read_ga(const TomlReader& r, const toml::table& t, GaConfig& g) {
    r.reject_unknown_keys(t, "ga",
                          {"generations", "archive_size", "initial_gaits", "first_random", "random_per_generation",
                           "mutation_per_generation", "pairing_per_generation", "rho", "mutation_probability", "seed"});
    r.read(t, "generations", "ga", g.generations, 1, 1000);
    r.read(t, "archive_size", "ga", g.archive_size, 1, 1000);
    r.read(t, "first_random", "ga", g.first_random, 0, 1000);
    r.read(t, "random_per_generation", "ga", g.random_per_generation, 0, 1000);
    r.read(t, "mutation_per_generation", "ga", g.mutation_per_generation, 0, 1000);
    r.read(t, "pairing_per_generation", "ga", g.pairing_per_generation, 0, 1000);
    r.read(t, "rho", "ga", g.rho, 0.0, 1.0);
    r.read(t, "mutation_probability", "ga", g.mutation_probability, 0.0, 1.0);
    if (const toml::node* n = t.get("seed")) {
        auto v = n->value_exact<int64_t>();
        if (!v || *v < 0) r.fail(n, "ga.seed", "must be a non-negative integer");
        g.seed = static_cast<uint64_t>(*v);
    }
    r.read(t, "initial_gaits", "ga", g.initial_gaits);
    if (const toml::node* n = t.get("initial_gaits")) {
        for (const auto& name : g.initial_gaits)
            if (!find_named_gait(name)) r.fail(n, "ga.initial_gaits", "unknown gait '" + name + "'");
    }
    if (g.initial_gaits.size() + static_cast<std::size_t>(g.first_random) == 0)
        r.fail(&t, "ga.first_random", "the first generation would be empty");
    if (g.random_per_generation + g.mutation_per_generation + g.pairing_per_generation == 0 && g.generations > 1)
        r.fail(&t, "ga.random_per_generation", "later generations would be empty");
}

void read_trial(const TomlReader& r, const toml::table& t, TrialConfig& c) {
    r.reject_unknown_keys(
        t, "trial",
        {"repeats", "cycles", "non_motion_threshold_mm", "non_motion_window_s", "max_retries", "alternate_direction",
         "pose_timeout_s", "done_timeout_s", "settle_s", "boundary_margin_mm"});
    r.read(t, "repeats", "trial", c.repeats, 1, 100);
    r.read(t, "cycles", "trial", c.cycles, 1, 100);
    r.read(t, "non_motion_threshold_mm", "trial", c.non_motion_threshold_mm, 0.0, 1000.0);
    r.read(t, "non_motion_window_s", "trial", c.non_motion_window_s, 0.1, 600.0);
    r.read(t, "max_retries", "trial", c.max_retries, 0, 100);
    r.read(t, "alternate_direction", "trial", c.alternate_direction);
    r.read(t, "pose_timeout_s", "trial", c.pose_timeout_s, 0.01, 60.0);
    r.read(t, "done_timeout_s", "trial", c.done_timeout_s, 0.0, 600.0);
    r.read(t, "settle_s", "trial", c.settle_s, 0.0, 60.0);
    r.read(t, "boundary_margin_mm", "trial", c.boundary_margin_mm, 0.0, 1000.0);
}

void read_sim_session(const TomlReader& r, const toml::table& t, SimSessionConfig& c) {
    r.read(t, "experimenter", "sim", c.experimenter);
}

void read_fitness(const TomlReader& r, const toml::table& t, FitnessConfig& f) {
    r.reject_unknown_keys(t, "fitness",
                          {"kv", "kd", "kw", "min_distance_mm", "path_step_mm", "median_window", "smooth_window",
                           "max_invalid_fraction", "max_gap_s", "min_samples"});
    r.read(t, "kv", "fitness", f.kv, 0.0, 10.0);
    r.read(t, "kd", "fitness", f.kd, 0.0, 10.0);
    r.read(t, "kw", "fitness", f.kw, 0.0, 10.0);
    r.read(t, "min_distance_mm", "fitness", f.min_distance_mm, 0.0, 1000.0);
    r.read(t, "path_step_mm", "fitness", f.path_step_mm, 0.01, 100.0);
    r.read(t, "median_window", "fitness", f.median_window, 1, 99);
    r.read(t, "smooth_window", "fitness", f.smooth_window, 1, 99);
    if (f.median_window % 2 == 0) r.fail(t.get("median_window"), "fitness.median_window", "must be odd");
    if (f.smooth_window % 2 == 0) r.fail(t.get("smooth_window"), "fitness.smooth_window", "must be odd");
    r.read(t, "max_invalid_fraction", "fitness", f.max_invalid_fraction, 0.0, 1.0);
    r.read(t, "max_gap_s", "fitness", f.max_gap_s, 0.0, 600.0);
    r.read(t, "min_samples", "fitness", f.min_samples, 2, 1000000);
}

void read_faults(const TomlReader& r, const toml::table& t, FaultConfig& f) {
    r.reject_unknown_keys(
        t, "faults",
        {"battery_low_mv", "battery_margin_mv", "battery_resume_mv", "battery_recover_s", "non_motion_in_a_row",
         "led_lost_in_a_row", "overcurrent_in_a_row", "check_period_s", "retry_min_s", "retry_max_s", "auto_retry_s"});
    r.read(t, "battery_low_mv", "faults", f.battery_low_mv, 0.0, 30000.0);
    r.read(t, "battery_margin_mv", "faults", f.battery_margin_mv, 0.0, 10000.0);
    r.read(t, "battery_resume_mv", "faults", f.battery_resume_mv, 0.0, 30000.0);
    r.read(t, "battery_recover_s", "faults", f.battery_recover_s, 0.0, 3600.0);
    r.read(t, "non_motion_in_a_row", "faults", f.non_motion_in_a_row, 1, 1000);
    r.read(t, "led_lost_in_a_row", "faults", f.led_lost_in_a_row, 1, 1000);
    r.read(t, "overcurrent_in_a_row", "faults", f.overcurrent_in_a_row, 1, 1000);
    r.read(t, "check_period_s", "faults", f.check_period_s, 0.01, 3600.0);
    r.read(t, "retry_min_s", "faults", f.retry_min_s, 0.01, 3600.0);
    r.read(t, "retry_max_s", "faults", f.retry_max_s, 0.01, 86400.0);
    r.read(t, "auto_retry_s", "faults", f.auto_retry_s, 0.0, 864000.0);
    if (f.battery_resume_mv < f.battery_low_mv)
        r.fail(t.get("battery_resume_mv"), "faults.battery_resume_mv", "must not be below faults.battery_low_mv");
    if (f.retry_max_s < f.retry_min_s)
        r.fail(t.get("retry_max_s"), "faults.retry_max_s", "must not be below faults.retry_min_s");
}

void read_notify(const TomlReader& r, const toml::table& t, NotifyConfig& n) {
    r.reject_unknown_keys(t, "notify", {"command", "timeout_s"});
    r.read(t, "command", "notify", n.command);
    r.read(t, "timeout_s", "notify", n.timeout_s, 0.1, 600.0);
}

// [sim]: the sim world's settings (a real robot ignores them).
void read_sim(const TomlReader& r, const toml::table& t, SessionConfig& c) {
    r.reject_unknown_keys(t, "sim", {"faults", "experimenter"});
    read_sim_session(r, t, c.sim);
    if (const auto* f = r.table(t, "faults", "sim")) read_sim_faults(r, *f, "sim.faults", c.sim_faults);
}

}  // namespace

std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open file");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw std::runtime_error(path + ": read error");
    return ss.str();
}

SessionConfig load_session_file(const std::string& path) { return load_session_text(read_text_file(path), path); }

SessionConfig load_session_text(std::string_view text, const std::string& source) {
    TomlReader r(source);
    toml::table root = r.parse(text);
    r.reject_unknown_keys(root, "", {"name", "ga", "bounds", "frozen", "trial", "fitness", "faults", "notify", "sim"});
    SessionConfig c;
    r.read(root, "name", "", c.name);
    if (const auto* t = r.table(root, "ga", "")) read_ga(r, *t, c.ga);
    if (const auto* t = r.table(root, "bounds", "")) read_bounds(r, *t, c.space);
    if (const auto* t = r.table(root, "frozen", "")) read_frozen(r, *t, c.space);
    if (const auto* t = r.table(root, "trial", "")) read_trial(r, *t, c.trial);
    if (const auto* t = r.table(root, "fitness", "")) read_fitness(r, *t, c.fitness);
    if (const auto* t = r.table(root, "faults", "")) read_faults(r, *t, c.faults);
    if (const auto* t = r.table(root, "notify", "")) read_notify(r, *t, c.notify);
    if (const auto* t = r.table(root, "sim", "")) read_sim(r, *t, c);
    return c;
}

}  // namespace gl::config
