// DIR/report.html of one training session, rebuilt from its journal alone (`gaitlab train`
// writes it at the end, `gaitlab report DIR` rebuilds it). Self-contained: inline SVG plots
// made by gnuplot, tables, no scripts or external resources. It shows
//   - the session settings (the session text stored in the journal) and its state;
//   - per generation the best score so far, the generation's best and mean (the paper's Figs. 7-8);
//   - the tracked trajectories of the best gait of generations 1, 4, 10, 15 over the
//     600 x 400 mm arena (the paper's Fig. 6; see analysis.h for shorter sessions);
//   - the best score against the number of trial attempts;
//   - the best gaits (genes, operator, parents, score, speed, energy);
//   - the invalid attempts by reason.
// Plot scripts, their data and SVGs stay in DIR/report-data/ (to re-plot by hand).
// Works for partial sessions (one generation, invalid trials, nothing scored yet).
// Throws GnuplotMissing (report/gnuplot.h) when gnuplot is not installed.
#pragma once
#include <string>
#include "trainer/journal.h"

namespace gl::report {

// Returns the path of the report written (DIR/report.html).
std::string write_report(const gl::trainer::Journal& journal, const std::string& dir);

std::string report_path(const std::string& dir);      // DIR/report.html
std::string report_data_dir(const std::string& dir);  // DIR/report-data

}  // namespace gl::report
