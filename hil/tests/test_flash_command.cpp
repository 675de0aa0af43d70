// `gaitlab flash` end to end without a board to program: avrdude is replaced by a script that
// records its arguments and answers like avrdude 7 does, and the "freshly flashed" board is the
// simulated one running the real image, whose HELLO the command must wait for.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "hil_board.h"

using namespace gl::hil::test;

#ifdef GAITLAB_CLI_EXE
namespace {

struct Run {
    int status;
    std::string out;
};

Run run(const std::string& cmd) {
    Run r{-1, ""};
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    REQUIRE(p);
    char buf[512];
    while (fgets(buf, sizeof buf, p)) r.out += buf;
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

// A stand-in avrdude: writes one argument per line to args_path and prints `answer`.
std::string fake_avrdude(const std::string& args_path, const std::string& answer, int status) {
    std::string path = temp_path("avrdude") + ".sh";
    std::ofstream s(path);
    s << "#!/bin/sh\nfor a in \"$@\"; do echo \"$a\"; done > '" << args_path << "'\n"
      << "printf '%s\\n' '" << answer << "'\nexit " << status << "\n";
    s.close();
    chmod(path.c_str(), 0755);
    return path;
}

const std::string kHex = std::string(GAITLAB_AVR_FW_ELF).substr(0, std::string(GAITLAB_AVR_FW_ELF).size() - 4) + ".hex";

}  // namespace

TEST_CASE("gaitlab flash runs avrdude with the bootloader protocol then waits for the new firmware's HELLO") {
    if (!real_board_port().empty()) {
        MESSAGE("skipped on the real board: this test fakes avrdude (flash a real board by hand)");
        return;
    }
    BoardConfig c;
    c.elf = GAITLAB_AVR_FW_ELF;
    SimulatedBoard board(c);
    const std::string args = temp_path("args") + ".txt";
    const std::string ok = fake_avrdude(args, "avrdude: Device signature = 0x1e950f (probably m328p)\n"
                                              "avrdude: 30158 bytes of flash verified", 0);
    Run r = run(std::string(GAITLAB_CLI_EXE) + " flash --port " + board.pty() + " --hex " + kHex + " --avrdude " + ok);
    CHECK(r.status == 0);
    CHECK(r.out.find("firmware running") != std::string::npos);
    CHECK(r.out.find("reset cause power_on") != std::string::npos);
    std::ifstream a(args);
    std::stringstream got;
    got << a.rdbuf();
    CHECK(got.str() == "-p\natmega328p\n-c\narduino\n-P\n" + board.pty() + "\n-b\n115200\n-D\n-U\nflash:w:" + kHex + ":i\n");

    // The old Nano bootloader's rate is passed through.
    r = run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --baud 57600 --port " + board.pty() + " --hex " + kHex + " --avrdude " + ok);
    CHECK(r.status == 0);
    std::ifstream a2(args);
    std::stringstream got2;
    got2 << a2.rdbuf();
    CHECK(got2.str().find("-b\n57600\n") != std::string::npos);
    std::remove(ok.c_str());
    std::remove(args.c_str());
}

TEST_CASE("gaitlab flash refuses a bad HEX file, an unknown baud rate, a failing avrdude and a wrong chip") {
    const std::string args = temp_path("args") + ".txt";
    const std::string ok = fake_avrdude(args, "avrdude: Device signature = 0x1e950f\navrdude: 10 bytes of flash verified", 0);
    const std::string bad_hex = temp_path("bad") + ".hex";
    {
        std::ofstream h(bad_hex);
        h << ":100000000C9434000C9446000C9446000C9446006A\n"   // good record
          << ":10001000FFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFF00\n"   // checksum wrong (should be F0)
          << ":00000001FF\n";
    }
    Run r = run(std::string(GAITLAB_CLI_EXE) + " flash --port /dev/null --hex " + bad_hex + " --avrdude " + ok);
    CHECK(r.status == 1);
    CHECK(r.out.find(bad_hex + ":2: checksum mismatch") != std::string::npos);
    std::ifstream none(args);
    CHECK_FALSE(none.good());   // avrdude never ran

    r = run(std::string(GAITLAB_CLI_EXE) + " flash --port /dev/null --baud 9600 --hex " + kHex + " --avrdude " + ok);
    CHECK(r.status == 1);
    CHECK(r.out.find("--baud 9600") != std::string::npos);

    const std::string sync = fake_avrdude(args, "avrdude: stk500_recv(): programmer is not responding\n"
                                                "avrdude: stk500_getsync() attempt 10 of 10: not in sync: resp=0x00", 1);
    r = run(std::string(GAITLAB_CLI_EXE) + " flash --port /dev/null --hex " + kHex + " --avrdude " + sync);
    CHECK(r.status == 1);
    CHECK(r.out.find("try --baud 57600") != std::string::npos);

    const std::string other = fake_avrdude(args, "avrdude: Device signature = 0x1e9587\navrdude: 10 bytes of flash verified", 0);
    r = run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --hex " + kHex + " --avrdude " + other);
    CHECK(r.status == 1);
    CHECK(r.out.find("0x1e950f") != std::string::npos);
    for (const auto& f : {ok, sync, other, bad_hex, args}) std::remove(f.c_str());
}
#endif
