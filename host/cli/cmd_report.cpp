// gaitlab report DIR: rebuilds DIR/trials.csv and DIR/report.html of a training session from
// its journal (DIR/journal.sqlite) alone, e.g. for a session that was killed, is still running
// elsewhere, or was trained before the report existed. Needs gnuplot (Debian gnuplot-nox).
#include <cstdio>
#include <memory>

#include "command.h"
#include "session/run_session.h"
#include "trainer/session_dir.h"

namespace {
gl::cli::CommandRegistrar reg("report", [](CLI::App& app) {
    auto dir = std::make_shared<std::string>();
    auto* sub = app.add_subcommand("report", "Rebuild DIR/report.html and DIR/trials.csv from DIR/journal.sqlite");
    sub->add_option("DIR", *dir, "session directory (holds journal.sqlite)")->required();
    sub->callback([dir] {
        std::string report = gl::session::rebuild_outputs(*dir);
        std::printf("trials:  %s\nreport:  %s\n", gl::trainer::trials_csv_path(*dir).c_str(), report.c_str());
    });
});
}  // namespace
