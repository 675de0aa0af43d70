// The runner's limits against stand-in programs (sh scripts). These measure wall-clock time on
// purpose: avrdude's own waits are real time, and so are the limits that stop it.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "flash/avrdude_run.h"

using namespace gl::flash;

namespace {

std::string script(const std::string& body) {
    static int n = 0;
    std::string path =
        std::string(GAITLAB_BINARY_DIR) + "/flash-fake-" + std::to_string(getpid()) + "-" + std::to_string(n++) + ".sh";
    std::ofstream s(path);
    s << "#!/bin/sh\n" << body << "\n";
    s.close();
    chmod(path.c_str(), 0755);
    return path;
}

}  // namespace

TEST_CASE("avrdude that stops making progress is stopped after the stall limit") {
    // The write reaches 10 %, then the program keeps printing the same error and never ends.
    const std::string s = script(
        "printf 'avrdude: AVR device initialized and ready to accept instructions\\n\\nWriting | #####'\n"
        "while true; do echo 'avrdude error: programmer is not responding' >&2; sleep 0.2; done");
    AvrdudeLog log;
    std::string echoed;
    const RunEnd e = run_avrdude({s}, {1.0, 60.0}, log, [&](std::string_view c) { echoed += c; });
    CHECK(e.limit == RunEnd::Limit::stall);
    CHECK(e.seconds >= 1.0);
    CHECK(e.seconds < 10.0);
    CHECK(log.write_percent() == 10);
    CHECK(echoed == log.text());
    CHECK(judge(log, e, FlashTarget{"/dev/x", find_board("uno"), 115200}).what.rfind("the write stopped at 10 %", 0) ==
          0);
    std::remove(s.c_str());
}

TEST_CASE("avrdude that keeps progressing but runs too long is stopped at the overall limit") {
    const std::string s = script(
        "printf 'avrdude: AVR device initialized and ready to accept instructions\\n\\nWriting | '\n"
        "while true; do printf '#'; sleep 0.1; done");
    AvrdudeLog log;
    const RunEnd e = run_avrdude({s}, {5.0, 1.5}, log);
    CHECK(e.limit == RunEnd::Limit::total);
    CHECK(e.seconds >= 1.5);
    CHECK(e.seconds < 10.0);
    CHECK(log.write_percent() > 0);
    std::remove(s.c_str());
}

TEST_CASE("the exit status is passed on and a missing program is reported") {
    const std::string s = script("echo 'avrdude: 10 bytes of flash verified'; exit 3");
    AvrdudeLog log;
    const RunEnd e = run_avrdude({s}, {}, log);
    CHECK(e.status == 3);
    CHECK(e.limit == RunEnd::Limit::none);
    CHECK(log.verified());
    std::remove(s.c_str());

    AvrdudeLog none;
    const RunEnd m = run_avrdude({"/nonexistent/avrdude"}, {}, none);
    CHECK(m.status == 127);
    CHECK(none.exec_failed());
}
