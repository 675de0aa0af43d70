#include "report/gnuplot.h"
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace gl::report {

namespace {
const char* const kMissing =
    "gnuplot not found: the report's plots need it; install the Debian package gnuplot-nox "
    "(scripts/setup.sh installs it), or point GAITLAB_GNUPLOT at a gnuplot executable";

bool executable(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write");
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
        s.replace(p, from.size(), to);
}
}  // namespace

std::string find_gnuplot() {
    std::string name = "gnuplot";
    if (const char* env = std::getenv("GAITLAB_GNUPLOT"); env && *env) {
        if (std::strchr(env, '/')) {
            if (executable(env)) return env;
            throw GnuplotMissing(std::string(kMissing) + " (GAITLAB_GNUPLOT=" + env + " is not an executable file)");
        }
        name = env;
    }
    const char* path = std::getenv("PATH");
    const std::string dirs = path ? path : "";
    for (std::size_t start = 0; start <= dirs.size();) {
        std::size_t end = dirs.find(':', start);
        if (end == std::string::npos) end = dirs.size();
        std::string d = dirs.substr(start, end - start);
        if (d.empty()) d = ".";
        if (executable(d + "/" + name)) return d + "/" + name;
        start = end + 1;
    }
    throw GnuplotMissing(std::string(kMissing) + " (no '" + name + "' on PATH)");
}

std::string svg_terminal(int width, int height) {
    return "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
           " dynamic enhanced font 'sans,12' background '#ffffff'\n";
}

std::string gp_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
}

std::string inline_svg(const std::string& svg, const std::string& id_prefix) {
    std::string s = svg;
    // Drop the prolog and doctype: the SVG goes inside an HTML document.
    for (const char* open : {"<?xml", "<!DOCTYPE"}) {
        std::size_t p = s.find(open);
        if (p != std::string::npos) {
            std::size_t e = s.find('>', p);
            if (e != std::string::npos) s.erase(p, e + 1 - p);
        }
    }
    std::size_t svg_at = s.find("<svg");
    if (svg_at != std::string::npos) s.erase(0, svg_at);
    const std::string px = id_prefix + "-";
    replace_all(s, " id='", " id='" + px);
    replace_all(s, " id=\"", " id=\"" + px);
    replace_all(s, "href='#", "href='#" + px);
    replace_all(s, "href=\"#", "href=\"#" + px);
    replace_all(s, "url(#", "url(#" + px);
    return s;
}

std::string run_gnuplot_svg(const std::string& script, const std::string& script_path, const std::string& svg_path,
                            const std::string& id_prefix) {
    const std::string exe = find_gnuplot();
    write_file(script_path, script);
    const std::string log_path = script_path + ".log";
    ::unlink(svg_path.c_str());

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<std::string> args{exe, script_path};
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    int rc = ::posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        if (rc == ENOENT || rc == EACCES)
            throw GnuplotMissing(std::string(kMissing) + " (" + exe + ": " + std::strerror(rc) + ")");
        throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) throw std::runtime_error("waiting for gnuplot: " + std::string(std::strerror(errno)));
    }
    std::string log = read_file(log_path);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("gnuplot failed on " + script_path + ":\n" + log);
    std::string svg = read_file(svg_path);
    if (svg.find("<svg") == std::string::npos)
        throw std::runtime_error("gnuplot wrote no SVG to " + svg_path + " (script " + script_path + ")\n" + log);
    return inline_svg(svg, id_prefix);
}

}  // namespace gl::report
