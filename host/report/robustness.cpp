#include "report/robustness.h"
#include <cmath>
#include "report/html.h"
#include "trainer/csv_export.h"
#include "trainer/plain_number.h"
#include "trainer/trial_runner.h"

namespace gl::report {

RobustnessResult run_robustness(const std::vector<RobustnessGait>& gaits, const std::vector<double>& payloads_g,
                                int repeats, const config::SessionConfig& cfg, const RigFactory& make_rig,
                                std::FILE* log) {
    RobustnessResult res;
    if (repeats < 1) throw std::invalid_argument("robustness: repeats must be at least 1");
    std::vector<std::vector<RobustnessRow>> by_gait(gaits.size());
    int total_attempts = 0;
    for (double payload : payloads_g) {
        std::unique_ptr<TrialRig> rig = make_rig(payload);
        trainer::TrialRunner runner(cfg.trial, cfg.fitness, rig->robot(), rig->poses());
        for (std::size_t gi = 0; gi < gaits.size(); ++gi) {
            RobustnessRow row;
            row.gait = gaits[gi].label;
            row.genes = gaits[gi].genes;
            row.payload_g = payload;
            std::vector<double> scores;
            for (int rep = 1; rep <= repeats; ++rep) {
                for (int attempt = 1; attempt <= cfg.trial.max_retries + 1; ++attempt) {
                    trainer::TrialLabel label{0, static_cast<int>(gi) + 1, rep, attempt,
                                              cfg.trial.alternate_direction && total_attempts % 2 == 1 ? -1 : 1};
                    trainer::TrialRecord rec = runner.run(gaits[gi].genes, label);
                    ++total_attempts;
                    ++row.attempts;
                    RobustnessTrial t{row.gait, payload, rep, attempt, rec.valid, rec.reason};
                    if (rec.valid) {
                        t.score = rec.score;
                        t.v_mm_s = rec.metrics.v_mm_s;
                        t.d_mm = rec.metrics.d_mm;
                        t.w_mj = rec.w_mj;
                        ++row.valid;
                        scores.push_back(t.score);
                        row.score += t.score;
                        row.v_mm_s += t.v_mm_s;
                        row.d_mm += t.d_mm;
                        row.w_mj += t.w_mj;
                    }
                    if (log)
                        std::fprintf(log, "robustness: %s payload %s g repeat %d attempt %d: %s\n", row.gait.c_str(),
                                     trainer::plain_number(payload).c_str(), rep, attempt,
                                     rec.valid ? ("score " + trainer::plain_number(rec.score) + ", " +
                                                  trainer::plain_number(rec.metrics.v_mm_s, 4) + " mm/s, " +
                                                  trainer::plain_number(rec.w_mj, 5) + " mJ")
                                                     .c_str()
                                               : ("invalid: " + rec.reason).c_str());
                    res.trials.push_back(std::move(t));
                    if (rec.valid) break;
                }
            }
            if (row.valid > 0) {
                const double n = row.valid;
                row.score /= n;
                row.v_mm_s /= n;
                row.d_mm /= n;
                row.w_mj /= n;
                if (row.valid > 1) {
                    double ss = 0;
                    for (double s : scores) ss += (s - row.score) * (s - row.score);
                    row.score_sd = std::sqrt(ss / (n - 1));
                }
            }
            by_gait[gi].push_back(row);
        }
    }
    for (auto& v : by_gait)
        for (auto& r : v) res.rows.push_back(std::move(r));
    return res;
}

std::string robustness_csv(const RobustnessResult& r) {
    std::string o = "gait,payload_g,repeat,attempt,valid,reason,d_mm,v_mm_s,w_mj,score\n";
    for (const auto& t : r.trials) {
        o += trainer::csv_field(t.gait) + "," + trainer::plain_number(t.payload_g) + "," + std::to_string(t.repeat) + "," +
             std::to_string(t.attempt) + "," + (t.valid ? "1" : "0") + "," + trainer::csv_field(t.reason);
        if (t.valid) {
            for (double x : {t.d_mm, t.v_mm_s, t.w_mj, t.score}) o += "," + trainer::plain_number(x, 8);
        } else {
            o += ",,,,";
        }
        o += "\n";
    }
    return o;
}

std::string robustness_text(const RobustnessResult& r) {
    std::string o;
    char line[512];
    std::snprintf(line, sizeof line, "%-32s %9s %7s %12s %10s %12s %10s\n", "gait", "payload_g", "valid", "score",
                  "score_sd", "speed_mm_s", "W_mJ");
    o += line;
    for (const auto& row : r.rows) {
        std::snprintf(line, sizeof line, "%-32s %9s %3d/%-3d %12s %10s %12s %10s\n", row.gait.c_str(),
                      trainer::plain_number(row.payload_g).c_str(), row.valid, row.attempts,
                      row.valid ? trainer::plain_number(row.score).c_str() : "-",
                      row.valid ? trainer::plain_number(row.score_sd, 3).c_str() : "-",
                      row.valid ? trainer::plain_number(row.v_mm_s, 4).c_str() : "-",
                      row.valid ? trainer::plain_number(row.w_mj, 5).c_str() : "-");
        o += line;
    }
    return o;
}

std::string robustness_html(const RobustnessResult& r) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& row : r.rows) {
        auto v = [&](double x) { return row.valid ? num(x) : std::string("&ndash;"); };
        rows.push_back({html_escape(row.gait), num(row.payload_g),
                        std::to_string(row.valid) + " / " + std::to_string(row.attempts), v(row.score), v(row.score_sd),
                        v(row.v_mm_s), v(row.d_mm), v(row.w_mj)});
    }
    return html_table(
        "robustness",
        {"gait", "payload (g)", "valid / attempts", "score", "score sd", "speed (mm/s)", "d (mm)", "W (mJ)"}, rows);
}

}  // namespace gl::report
