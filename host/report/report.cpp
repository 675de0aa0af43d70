#include "report/report.h"
#include <cmath>
#include <filesystem>
#include "report/analysis.h"
#include "report/arena_events.h"
#include "report/gnuplot.h"
#include "report/html.h"
#include "trainer/generation_planner.h"

namespace gl::report {

namespace fs = std::filesystem;

namespace {

// The paper's arena (Fig. 5; config/arena.toml): x along the 600 mm side, y along 400 mm.
constexpr double kArenaX = 600, kArenaY = 400;

std::string opt_num(bool have, double x) { return have ? num(x) : "?"; }

std::string empty_plot(const std::string& text) {
    return "set label 99 " + gp_quote(text) + " at graph 0.5, graph 0.5 center\nplot NaN notitle\n";
}

std::string operator_text(const trainer::JournalGait& g) {
    std::string op(trainer::to_string(g.op));
    if (!g.name.empty()) op += " (" + g.name + ")";
    return html_escape(op);
}

std::string parents_text(const trainer::JournalGait& g) {
    std::string o;
    for (int p : g.parents) o += (o.empty() ? "" : ", ") + std::to_string(p);
    return o.empty() ? "&ndash;" : o;
}

std::string score_plot(const SessionAnalysis& a, const std::string& data) {
    std::string dat = "# generation gen_best gen_mean best_so_far  ('?' = no scored gait)\n";
    bool any = false;
    for (const auto& g : a.generations) {
        dat += std::to_string(g.generation) + " " + (g.best_gait ? num(g.best, 8) : "?") + " " +
               (g.scored ? num(g.mean, 8) : "?") + " " + (g.best_so_far_gait ? num(g.best_so_far, 8) : "?") + "\n";
        any = any || g.best_gait.has_value();
    }
    const std::string dat_path = data + "/score.dat";
    write_text_file(dat_path, dat);
    const int n = std::max(1, static_cast<int>(a.generations.size()));
    std::string gp = svg_terminal(800, 420) + "set output " + gp_quote(data + "/score.svg") + "\n" +
                     "set datafile missing '?'\nset title 'Score per generation'\n"
                     "set xlabel 'generation'\nset ylabel 'score S'\nset format y '%g'\nset grid\n"
                     "set key top left\nset xtics 1\nset xrange [0.5:" +
                     std::to_string(n) + ".5]\n";
    if (!any) {
        gp += "set yrange [0:1]\n" + empty_plot("no gait scored yet");
    } else {
        gp += "set yrange [0:*]\nplot " + gp_quote(dat_path) +
              " using 1:4 with linespoints lw 2 pt 13 ps 1.2 lc rgb '#1f5fa8' title 'best so far', \\\n  '' using 1:2 "
              "with points pt 7 ps 0.9 lc rgb '#d9541e' title 'best of the generation', \\\n  '' using 1:3 with "
              "linespoints dt 2 pt 6 lc rgb '#555555' title 'mean of the generation'\n";
    }
    return run_gnuplot_svg(gp, data + "/score.gp", data + "/score.svg", "score");
}

std::string trajectory_plot(const SessionAnalysis& a, const trainer::Journal& j, const std::string& data,
                            std::vector<std::vector<std::string>>& rows) {
    std::vector<int> gens = trajectory_generations(static_cast<int>(a.generations.size()));
    const int panels = std::max<int>(1, static_cast<int>(gens.size()));
    const int cols = panels == 1 ? 1 : 2, lines = (panels + 1) / 2;
    std::string gp =
        svg_terminal(cols * 450, lines * 330) + "set output " + gp_quote(data + "/trajectories.svg") + "\n";
    gp += "set size ratio -1\nset xrange [-20:" + num(kArenaX + 20) + "]\nset yrange [-20:" + num(kArenaY + 20) +
          "]\nset xtics 100\nset ytics 100\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\nset key bottom right font ',9'\n";
    gp += "set object 1 rect from 0,0 to " + num(kArenaX) + "," + num(kArenaY) +
          " fc rgb '#f6f2e6' fs solid 1.0 border lc rgb '#444444' behind\n";
    gp += "set multiplot layout " + std::to_string(lines) + "," + std::to_string(cols) +
          " title 'Trajectories of the best gait of each generation (arena 600 x 400 mm)'\n";
    if (gens.empty()) gp += "set title 'no generation planned yet'\n" + empty_plot("no generation planned yet");
    for (int gen : gens) {
        const GenerationStats& gs = a.generations.at(static_cast<std::size_t>(gen - 1));
        gp += "unset label 99\n";
        const GaitStats* g = gs.best_gait ? a.find_gait(*gs.best_gait) : nullptr;
        if (!g) {
            gp += "set title " + gp_quote("generation " + std::to_string(gen)) + "\n" +
                  empty_plot("no gait scored in this generation");
            rows.push_back({std::to_string(gen), "&ndash;", "&ndash;", "&ndash;", "0"});
            continue;
        }
        std::string dat = "# t_s x_mm y_mm (valid samples); one block per valid repeat\n";
        int blocks = 0;
        for (int64_t id : g->valid_trial_ids) {
            trainer::Track tr = j.track(id);
            if (blocks > 0) dat += "\n\n";
            dat += "# trial " + std::to_string(id) + "\n";
            for (const auto& s : tr)
                if (s.valid && std::isfinite(s.x_mm) && std::isfinite(s.y_mm))
                    dat += num(s.t_s, 8) + " " + num(s.x_mm, 8) + " " + num(s.y_mm, 8) + "\n";
            ++blocks;
        }
        const std::string dat_path = data + "/track-gen" + std::to_string(gen) + ".dat";
        write_text_file(dat_path, dat);
        gp += "set title " +
              gp_quote("generation " + std::to_string(gen) + ": gait " + std::to_string(g->gait.gait) +
                       ", S = " + num(g->score, 4) + ", v = " + num(g->v_mm_s, 3) + " mm/s") +
              " font ',10'\n";
        gp += "plot for [i=0:" + std::to_string(blocks - 1) + "] " + gp_quote(dat_path) +
              " index i using 2:3 with lines lw 2 title sprintf('repeat %d', i+1), \\\n  for [i=0:" +
              std::to_string(blocks - 1) + "] " + gp_quote(dat_path) +
              " index i every ::0::0 using 2:3 with points pt 7 ps 0.8 lc rgb 'black' notitle\n";
        rows.push_back(
            {std::to_string(gen), std::to_string(g->gait.gait), num(g->score), num(g->v_mm_s), std::to_string(blocks)});
    }
    gp += "unset multiplot\n";
    return run_gnuplot_svg(gp, data + "/trajectories.gp", data + "/trajectories.svg", "traj");
}

std::string trials_plot(const SessionAnalysis& a, const std::string& data) {
    std::string dat = "# attempts valid_trials best_score best_gait improved (1: the best improved here, 0: the end)\n";
    for (const auto& p : a.best_vs_trials)
        dat += std::to_string(p.attempts) + " " + std::to_string(p.valid_trials) + " " + num(p.best, 8) + " " +
               std::to_string(p.best_gait) + " 1\n";
    if (!a.best_vs_trials.empty()) {
        const auto& last = a.best_vs_trials.back();
        dat += std::to_string(a.attempts) + " " + std::to_string(a.valid_trials) + " " + num(last.best, 8) + " " +
               std::to_string(last.best_gait) + " 0\n";
    }
    const std::string dat_path = data + "/best-vs-trials.dat";
    write_text_file(dat_path, dat);
    std::string gp = svg_terminal(800, 380) + "set output " + gp_quote(data + "/best-vs-trials.svg") + "\n" +
                     "set title 'Best score against the number of trial attempts'\n"
                     "set xlabel 'trial attempts (valid and invalid)'\nset ylabel 'best score S so far'\n"
                     "set format y '%g'\nset grid\nset key off\n";
    if (a.best_vs_trials.empty()) {
        gp += "set xrange [0:" + std::to_string(std::max(1, a.attempts)) + "]\nset yrange [0:1]\n" +
              empty_plot("no gait scored yet");
    } else {
        gp += "set xrange [0:" + std::to_string(std::max(1, a.attempts)) + "]\nset yrange [0:*]\nplot " +
              gp_quote(dat_path) +
              " using 1:3 with steps lw 2 lc rgb '#1f5fa8', '' using 1:($5 > 0 ? $3 : NaN) with points pt 7 "
              "lc rgb '#1f5fa8'\n";
    }
    return run_gnuplot_svg(gp, data + "/best-vs-trials.gp", data + "/best-vs-trials.svg", "trials");
}

}  // namespace

std::string report_path(const std::string& dir) { return (fs::path(dir) / "report.html").string(); }
std::string report_data_dir(const std::string& dir) { return (fs::path(dir) / "report-data").string(); }

std::string write_report(const gl::trainer::Journal& journal, const std::string& dir) {
    find_gnuplot();  // fail before any work when it is missing
    const SessionAnalysis a = analyse_session(journal);
    const std::string data = fs::absolute(report_data_dir(dir)).string();
    fs::create_directories(data);

    const auto& cfg = a.config;
    std::string b;
    b += "<h1>gaitlab session report: " + html_escape(cfg.name) + "</h1>\n";
    b += "<p>Journal <code>" + html_escape(a.journal_path) + "</code>, written " + now_text() + ".</p>\n";
    b += "<p id=\"state\">" +
         std::string(a.complete ? "Session complete" : "<strong>Partial session</strong> (not finished)") + ": " +
         std::to_string(a.generations_planned) + " of " + std::to_string(cfg.ga.generations) +
         " generations planned, " + std::to_string(a.gaits.size()) + " gaits, " + std::to_string(a.attempts) +
         " trial attempts (" + std::to_string(a.valid_trials) + " valid, " + std::to_string(a.invalid_trials) +
         " invalid), each gait scored as the mean of " + std::to_string(cfg.trial.repeats) + " valid repeats.";
    if (a.best_gait) {
        const GaitStats* g = a.find_gait(*a.best_gait);
        b += " Best gait: <strong>" + std::to_string(g->gait.gait) + "</strong> (generation " +
             std::to_string(g->gait.generation) + "), score " + num(g->score) + ", " + num(g->v_mm_s) + " mm/s.";
    } else {
        b += " No gait scored yet.";
    }
    b += "</p>\n";

    b += "<h2>Session settings</h2>\n<p>GA seed " + std::to_string(cfg.ga.seed) + ", " +
         std::to_string(cfg.ga.generations) + " generations, archive of " + std::to_string(cfg.ga.archive_size) +
         ", fitness S = v<sup>" + num(cfg.fitness.kv) + "</sup> d<sup>" + num(cfg.fitness.kd) + "</sup> / (W<sup>" +
         num(cfg.fitness.kw) + "</sup> L<sub>path</sub>).";
    std::string frozen;
    auto names = gene_names();
    for (std::size_t i = 0; i < names.size(); ++i)
        if (cfg.space.frozen[i]) frozen += (frozen.empty() ? "" : ", ") + names[i] + " = " + num(*cfg.space.frozen[i]);
    b += frozen.empty() ? " No frozen genes (active back)." : " Frozen genes: " + frozen + ".";
    b += "</p>\n<p class=\"note\">Session file as journaled (" + html_escape(a.session_source) +
         "):</p>\n<pre id=\"session-text\">" + html_escape(a.session_text) + "</pre>\n";

    b += "<h2>Score per generation</h2>\n";
    b += html_figure("plot-score", score_plot(a, data),
                     "Best score so far (the paper's Figs. 7 and 8), the best and the mean score of the gaits scored "
                     "in each generation.");
    std::vector<std::vector<std::string>> gen_rows;
    for (const auto& g : a.generations)
        gen_rows.push_back({std::to_string(g.generation), std::to_string(g.planned), std::to_string(g.scored),
                            g.best_gait ? std::to_string(*g.best_gait) : "&ndash;",
                            opt_num(g.best_gait.has_value(), g.best), opt_num(g.scored > 0, g.mean),
                            g.best_so_far_gait ? std::to_string(*g.best_so_far_gait) : "&ndash;",
                            opt_num(g.best_so_far_gait.has_value(), g.best_so_far)});
    b += html_table("generations",
                    {"generation", "gaits", "scored", "best gait", "best score", "mean score", "best gait so far",
                     "best score so far"},
                    gen_rows);

    b += "<h2>Trajectories</h2>\n";
    std::vector<std::vector<std::string>> traj_rows;
    std::string traj = trajectory_plot(a, journal, data, traj_rows);
    b += html_figure("plot-trajectories", traj,
                     "Tracked LED path of every valid repeat of the best gait of the generation over the arena "
                     "(the paper's Fig. 6); the dot marks each repeat's start. Repeats alternate forward and "
                     "backward.");
    b += html_table("trajectories", {"generation", "gait", "score", "speed (mm/s)", "tracks"}, traj_rows);

    b += "<h2>Best score against trials</h2>\n";
    b += html_figure("plot-trials", trials_plot(a, data),
                     "Best gait score so far against the number of trial attempts journaled (invalid attempts count: "
                     "they cost time too).");

    b += "<h2>Best gaits</h2>\n";
    std::vector<std::vector<std::string>> best_rows;
    int rank = 0;
    for (const GaitStats* g : a.ranking(std::max(10, cfg.ga.archive_size))) {
        std::vector<std::string> r{std::to_string(++rank), std::to_string(g->gait.gait),
                                   std::to_string(g->gait.generation), operator_text(g->gait), parents_text(g->gait)};
        for (auto& c : gene_cells(g->gait.genes)) r.push_back(c);
        for (double x : {g->score, g->v_mm_s, g->d_mm, g->lpath_mm, g->w_mj}) r.push_back(num(x));
        best_rows.push_back(std::move(r));
    }
    std::vector<std::string> hdr{"rank", "gait", "generation", "operator", "parents"};
    for (auto& n : names) hdr.push_back(n);
    for (const char* h : {"score", "speed (mm/s)", "d (mm)", "L<sub>path</sub> (mm)", "W (mJ)"}) hdr.push_back(h);
    if (best_rows.empty()) b += "<p>No gait scored yet.</p>\n";
    b += html_table("best-gaits", hdr, best_rows);
    b += "<p class=\"note\">Means over the gait's valid repeats. Genes in spec §3 order (phases and duties as "
         "fractions of the cycle T).</p>\n";

    b += arena_events_html(journal, a.attempts);

    b += "<h2>Invalid trials</h2>\n<p>" + std::to_string(a.invalid_trials) + " of " + std::to_string(a.attempts) +
         " attempts were invalid (the measurement failed; they were retried, not scored).</p>\n";
    std::vector<std::vector<std::string>> inv_rows;
    for (const auto& r : a.invalid_by_reason)
        inv_rows.push_back({html_escape(r.category), std::to_string(r.count), html_escape(r.example)});
    b += html_table("invalid", {"reason", "attempts", "example"}, inv_rows);

    std::string path = report_path(dir);
    write_file_atomic(path, html_page("gaitlab report: " + cfg.name, b));
    return path;
}

}  // namespace gl::report
