// A shell command run to its end (the `gaitlab flash` tests): its exit status, stdout and
// stderr together, and how long it took.
#pragma once
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace gl::hil::test {

struct ShellRun {
    int status = -1;  // the exit status; -1 when the command did not exit (a signal)
    std::string out;  // stdout and stderr, interleaved as written
    double seconds = 0;
};

inline ShellRun shell_run(const std::string& cmd) {
    const auto t0 = std::chrono::steady_clock::now();
    ShellRun r;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    REQUIRE(p);
    char buf[512];
    while (fgets(buf, sizeof buf, p)) r.out += buf;
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

}  // namespace gl::hil::test
