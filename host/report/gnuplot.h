// gnuplot as a subprocess (Debian package gnuplot-nox): spawned with posix_spawnp and an
// argument vector (no shell), the script and its data in files, stderr into a log file next
// to the script. The SVG it writes is returned ready to inline into an HTML page.
#pragma once
#include <stdexcept>
#include <string>

namespace gl::report {

// No gnuplot on PATH (the message names the program and the Debian package).
class GnuplotMissing : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The gnuplot executable: $GAITLAB_GNUPLOT if set, else "gnuplot" looked up on PATH.
// Throws GnuplotMissing if it cannot be found.
std::string find_gnuplot();

// SVG terminal line used by every plot: "set terminal svg size W,H dynamic ..." .
std::string svg_terminal(int width, int height);

// Writes `script` to script_path, runs gnuplot on it (the script must `set output` to
// svg_path), and returns the SVG with its XML prolog removed and its element ids prefixed with
// id_prefix (several plots share one HTML page). Throws GnuplotMissing or std::runtime_error
// (with gnuplot's stderr) if the plot fails.
std::string run_gnuplot_svg(const std::string& script, const std::string& script_path, const std::string& svg_path,
                            const std::string& id_prefix);

// A quoted gnuplot string literal (single quotes; embedded quotes doubled).
std::string gp_quote(const std::string& s);

// Prefixes every id='..' / id=".." and every #.. reference (href, url()) with prefix; drops the
// <?xml ...?> prolog and any DOCTYPE. Exposed for tests.
std::string inline_svg(const std::string& svg, const std::string& id_prefix);

}  // namespace gl::report
