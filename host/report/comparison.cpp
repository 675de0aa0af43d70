#include "report/comparison.h"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include "report/analysis.h"
#include "report/gnuplot.h"
#include "report/html.h"
#include "trainer/session_dir.h"

namespace gl::report {

namespace fs = std::filesystem;

namespace {

struct Loaded {
    ArmSession s;
    std::optional<SessionAnalysis> a;  // empty: no journal yet
};

std::vector<Loaded> load(const std::vector<ArmSession>& sessions) {
    std::vector<Loaded> out;
    for (const auto& s : sessions) {
        Loaded l{s, std::nullopt};
        const std::string jp = trainer::journal_path(s.dir);
        if (fs::exists(jp)) l.a = analyse_session(trainer::Journal::open(jp));
        out.push_back(std::move(l));
    }
    return out;
}

std::vector<std::string> arm_order(const std::vector<ArmSession>& sessions) {
    std::vector<std::string> arms;
    for (const auto& s : sessions)
        if (std::find(arms.begin(), arms.end(), s.arm) == arms.end()) arms.push_back(s.arm);
    return arms;
}

std::vector<ArmStats> stats_of(const std::vector<Loaded>& loaded, const std::vector<std::string>& arms) {
    std::vector<ArmStats> out;
    for (const auto& arm : arms) {
        ArmStats st;
        st.arm = arm;
        std::size_t longest = 0;
        for (const auto& l : loaded)
            if (l.s.arm == arm && l.a) longest = std::max(longest, l.a->generations.size());
        for (std::size_t gi = 0; gi < longest; ++gi) {
            ArmGeneration g;
            g.generation = static_cast<int>(gi) + 1;
            std::vector<double> v;
            double means = 0;
            for (const auto& l : loaded) {
                if (l.s.arm != arm || !l.a || gi >= l.a->generations.size()) continue;
                const GenerationStats& gs = l.a->generations[gi];
                if (gs.best_so_far_gait) v.push_back(gs.best_so_far);
                if (gs.scored > 0) {
                    ++g.n_mean;
                    means += gs.mean;
                }
            }
            g.n = static_cast<int>(v.size());
            if (g.n > 0) {
                double sum = 0;
                for (double x : v) sum += x;
                g.mean = sum / g.n;
                g.min = *std::min_element(v.begin(), v.end());
                g.max = *std::max_element(v.begin(), v.end());
                if (g.n > 1) {
                    double ss = 0;
                    for (double x : v) ss += (x - g.mean) * (x - g.mean);
                    g.sd = std::sqrt(ss / (g.n - 1));
                }
            }
            if (g.n_mean > 0) g.mean_of_means = means / g.n_mean;
            st.generations.push_back(g);
        }
        out.push_back(std::move(st));
    }
    return out;
}

const char* arm_colour(std::size_t i) {
    static const char* c[] = {"#1f5fa8", "#d9541e", "#2a9d3a", "#8e44ad"};
    return c[i % 4];
}
// Diamonds for the first arm (active back) and circles for the second, as in the paper's Fig. 8.
int arm_point(std::size_t i) {
    static const int p[] = {13, 7, 5, 9};
    return p[i % 4];
}

std::string plot(const std::vector<ArmStats>& st, const std::string& data, bool best, const std::string& name) {
    std::size_t longest = 0;
    bool any = false;
    std::vector<std::string> files;
    for (std::size_t i = 0; i < st.size(); ++i) {
        std::string dat = "# generation n mean sd min max n_mean mean_of_means ('?' = no value)\n";
        for (const auto& g : st[i].generations) {
            dat += std::to_string(g.generation) + " " + std::to_string(g.n) + " " + (g.n ? num(g.mean, 8) : "?") + " " +
                   (g.n ? num(g.sd, 8) : "?") + " " + (g.n ? num(g.min, 8) : "?") + " " + (g.n ? num(g.max, 8) : "?") +
                   " " + std::to_string(g.n_mean) + " " + (g.n_mean ? num(g.mean_of_means, 8) : "?") + "\n";
            any = any || (best ? g.n > 0 : g.n_mean > 0);
        }
        longest = std::max(longest, st[i].generations.size());
        files.push_back(data + "/" + name + "-" + std::to_string(i + 1) + ".dat");
        write_text_file(files.back(), dat);
    }
    std::string gp = svg_terminal(800, 440) + "set output " + gp_quote(data + "/" + name + ".svg") + "\n" +
                     "set datafile missing '?'\nset xlabel 'generation'\nset format y '%g'\nset grid\n"
                     "set key top left\nset xtics 1\nset xrange [0.5:" +
                     std::to_string(std::max<std::size_t>(1, longest)) + ".5]\n";
    gp += best
              ? "set title 'Best score so far per generation: mean over seeds, band = min..max'\nset ylabel 'score S'\n"
              : "set title 'Mean score of each generation: mean over seeds'\nset ylabel 'score S'\n";
    if (!any) {
        gp += "set yrange [0:1]\nset label 99 'no gait scored yet' at graph 0.5, graph 0.5 center\nplot NaN notitle\n";
    } else {
        gp += "set yrange [0:*]\nset style fill transparent solid 0.18 noborder\nplot ";
        for (std::size_t i = 0; i < st.size(); ++i) {
            const std::string f = gp_quote(files[i]), col = gp_quote(arm_colour(i));
            const std::string title = gp_quote(st[i].arm);
            if (i) gp += ", \\\n  ";
            if (best)
                gp += f + " using 1:5:6 with filledcurves lc rgb " + col + " notitle, \\\n  " + f +
                      " using 1:3:4 with yerrorbars lc rgb " + col + " pt " + std::to_string(arm_point(i)) +
                      " ps 1.2 notitle, \\\n  " + f + " using 1:3 with lines lw 2 lc rgb " + col + " title " + title;
            else
                gp += f + " using 1:8 with linespoints lw 2 pt " + std::to_string(arm_point(i)) + " lc rgb " + col +
                      " title " + title;
        }
        gp += "\n";
    }
    return run_gnuplot_svg(gp, data + "/" + name + ".gp", data + "/" + name + ".svg", name);
}

}  // namespace

std::vector<ArmStats> compare_arms(const std::vector<ArmSession>& sessions) {
    return stats_of(load(sessions), arm_order(sessions));
}

std::string write_comparison(const std::vector<ArmSession>& sessions, const std::string& dir,
                             const RobustnessResult* robustness) {
    find_gnuplot();
    const auto loaded = load(sessions);
    const auto arms = arm_order(sessions);
    const auto st = stats_of(loaded, arms);
    const std::string data = fs::absolute(fs::path(dir) / "comparison-data").string();
    fs::create_directories(data);

    std::string b = "<h1>gaitlab experiment: ";
    for (std::size_t i = 0; i < arms.size(); ++i) b += (i ? " vs " : "") + html_escape(arms[i]);
    b += "</h1>\n<p>Written " + now_text() + ". " + std::to_string(sessions.size()) +
         " sub-sessions (one per arm and GA seed). The paper's Fig. 8 compares an active back joint (back genes "
         "evolve) with a passive one (back genes frozen at 0) generation by generation.</p>\n";

    b += "<h2>Best score per generation</h2>\n";
    b += html_figure("plot-compare-best", plot(st, data, true, "compare-best"),
                     "Best score so far at each generation, mean over the seeds (line; diamonds: first arm, circles: "
                     "second), error bars &plusmn;1 sample standard deviation, shaded band min..max over the seeds.");
    b += "<h2>Mean score per generation</h2>\n";
    b += html_figure("plot-compare-mean", plot(st, data, false, "compare-mean"),
                     "Mean score of the gaits scored in each generation, averaged over the seeds.");

    b += "<h2>Per-generation statistics</h2>\n";
    for (const auto& a : st) {
        std::vector<std::vector<std::string>> rows;
        for (const auto& g : a.generations) {
            auto v = [&](double x, bool have) { return have ? num(x) : std::string("&ndash;"); };
            rows.push_back({std::to_string(g.generation), std::to_string(g.n), v(g.mean, g.n > 0), v(g.sd, g.n > 1),
                            v(g.min, g.n > 0), v(g.max, g.n > 0), std::to_string(g.n_mean),
                            v(g.mean_of_means, g.n_mean > 0)});
        }
        b += "<h3>" + html_escape(a.arm) + "</h3>\n";
        b += html_table(
            "stats-" + a.arm,
            {"generation", "seeds", "best so far: mean", "sd", "min", "max", "seeds scored", "generation mean"}, rows);
    }

    b += "<h2>Final best gaits</h2>\n";
    std::vector<std::vector<std::string>> rows;
    for (const auto& l : loaded) {
        std::string link = fs::relative(fs::absolute(fs::path(l.s.dir) / "report.html"), fs::absolute(dir)).string();
        std::vector<std::string> r{html_escape(l.s.arm), std::to_string(l.s.seed)};
        if (!l.a) {
            r.push_back("not started");
            for (int i = 0; i < 3 + 12 + 3; ++i) r.push_back("&ndash;");
            rows.push_back(r);
            continue;
        }
        r.push_back(std::string(l.a->complete ? "complete" : "partial") + ", " +
                    std::to_string(l.a->generations_planned) + "/" + std::to_string(l.a->config.ga.generations) +
                    " gen. (<a href=\"" + html_escape(link) + "\">report</a>)");
        const GaitStats* g = l.a->best_gait ? l.a->find_gait(*l.a->best_gait) : nullptr;
        if (!g) {
            for (int i = 0; i < 3 + 12 + 3; ++i) r.push_back("&ndash;");
        } else {
            r.push_back(std::to_string(g->gait.gait));
            r.push_back(std::to_string(g->gait.generation));
            r.push_back(std::string(trainer::to_string(g->gait.op)));
            for (auto& c : gene_cells(g->gait.genes)) r.push_back(c);
            r.push_back(num(g->score));
            r.push_back(num(g->v_mm_s));
            r.push_back(num(g->w_mj));
        }
        rows.push_back(std::move(r));
    }
    std::vector<std::string> hdr{"arm", "seed", "session", "best gait", "generation", "operator"};
    for (auto& n : gene_names()) hdr.push_back(n);
    for (const char* h : {"score", "speed (mm/s)", "W (mJ)"}) hdr.push_back(h);
    b += html_table("final-best", hdr, rows);

    if (robustness && !robustness->rows.empty()) {
        b += "<h2>Payload robustness</h2>\n<p>The best gaits re-scored with an added payload on the body (means over "
             "the valid repeats; every attempt is in robustness.csv).</p>\n" +
             robustness_html(*robustness);
    }

    std::string path = (fs::path(dir) / "comparison.html").string();
    write_file_atomic(path, html_page("gaitlab experiment comparison", b));
    return path;
}

}  // namespace gl::report
