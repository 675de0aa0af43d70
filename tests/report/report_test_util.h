// Helpers of the report suite: scratch dirs, small sessions on the analytic robot, HTML table parsing.
#pragma once
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include "config/session_file.h"
#include "trainer/journal.h"
#include "trainer/session_runner.h"
#include "trainer/analytic_robot.h"

namespace rt {

namespace fs = std::filesystem;

inline std::string scratch(const std::string& name) {
    fs::path p = fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / ("report-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

inline std::string small_session(int generations, unsigned seed, bool passive = false) {
    std::string s = "name = \"" + std::string(passive ? "passive" : "active") +
                    "-small\"\n[ga]\ngenerations = " + std::to_string(generations) +
                    "\ninitial_gaits = [\"walk\", \"trot\", \"gallop\"]\nfirst_random = 2\nrandom_per_generation = 1\n"
                    "mutation_per_generation = 2\npairing_per_generation = 2\narchive_size = 3\nseed = " +
                    std::to_string(seed) + "\n[trial]\nrepeats = 2\n";
    if (passive) s += "[frozen]\nphib = 0\npsib = 0\n";
    return s;
}

struct StopAfter : gl::trainer::ProgressReporter {
    gl::trainer::SessionRunner* runner = nullptr;
    int n = 0, count = 0;
    void trial_finished(const gl::trainer::Progress&, bool, double, const std::string&) override {
        if (++count == n && runner) runner->request_stop();
    }
};

// Runs a session into dir/journal.sqlite with the analytic robot; stop_after > 0 stops early.
inline gl::trainer::SessionSummary run_analytic_session(const std::string& dir, const std::string& text,
                                                        int fail_one_in = 0, int stop_after = 0) {
    using namespace gl::trainer;
    Journal j = Journal::create(dir + "/journal.sqlite", text, "test.toml");
    auto cfg = gl::config::load_session_text(j.session_text(), j.session_source());
    AnalyticRobotOptions opt;
    opt.fail_one_in = fail_one_in;
    AnalyticRobot robot(opt);
    StopAfter progress;
    SessionRunner runner(cfg, robot, robot, j, progress);
    progress.runner = &runner;
    progress.n = stop_after;
    return runner.run();
}

inline std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
}

inline int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
    return n;
}

// Body rows of <table id="id">, each a vector of cell texts.
inline std::vector<std::vector<std::string>> table_rows(const std::string& html, const std::string& id) {
    std::vector<std::vector<std::string>> rows;
    auto start = html.find("<table id=\"" + id + "\">");
    if (start == std::string::npos) return rows;
    auto end = html.find("</table>", start);
    auto body = html.find("<tbody>", start);
    for (auto p = html.find("<tr>", body); p != std::string::npos && p < end; p = html.find("<tr>", p + 4)) {
        auto e = html.find("</tr>", p);
        std::vector<std::string> cells;
        for (auto c = html.find("<td>", p); c != std::string::npos && c < e; c = html.find("<td>", c + 4)) {
            auto ce = html.find("</td>", c);
            cells.push_back(html.substr(c + 4, ce - c - 4));
        }
        rows.push_back(cells);
    }
    return rows;
}

// Independent per-generation figures from the journal: gait -> mean over valid repeats (only
// gaits with all repeats valid), then per generation the max and the running max.
struct GenTruth {
    bool scored = false;
    double best = 0, mean = 0, so_far = 0;
    int best_gait = 0;
};
inline std::map<int, GenTruth> truth(const gl::trainer::Journal& j, int repeats) {
    std::map<int, std::pair<double, int>> sums;
    for (const auto& t : j.trials())
        if (t.valid) {
            sums[t.label.gait].first += t.score;
            sums[t.label.gait].second += 1;
        }
    std::map<int, GenTruth> out;
    std::map<int, int> n;
    for (const auto& g : j.gaits()) {
        auto& gt = out[g.generation];
        auto it = sums.find(g.gait);
        if (it == sums.end() || it->second.second < repeats) continue;
        double s = it->second.first / it->second.second;
        if (!gt.scored || s > gt.best) {
            gt.best = s;
            gt.best_gait = g.gait;
        }
        gt.scored = true;
        gt.mean += s;
        n[g.generation] += 1;
    }
    double so_far = 0;
    bool have = false;
    for (auto& [gen, gt] : out) {
        if (gt.scored) gt.mean /= n[gen];
        if (gt.scored && (!have || gt.best > so_far)) so_far = gt.best, have = true;
        gt.so_far = so_far;
    }
    return out;
}

// Sets an environment variable for the scope.
struct ScopedEnv {
    std::string name;
    bool had = false;
    std::string old;
    ScopedEnv(const char* n, const char* value) : name(n) {
        if (const char* v = std::getenv(n)) had = true, old = v;
        if (value) setenv(n, value, 1);
        else unsetenv(n);
    }
    ~ScopedEnv() {
        if (had) setenv(name.c_str(), old.c_str(), 1);
        else unsetenv(name.c_str());
    }
};

}  // namespace rt
