// `gaitlab flash` end to end without a board to program: avrdude is replaced by a script that
// records its arguments and answers like avrdude 7 does, and the "freshly flashed" board is the
// simulated one running the real image, whose HELLO the command must wait for.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "hil_board.h"
#include "shell_run.h"

using namespace gl::hil::test;

#ifdef GAITLAB_CLI_EXE
namespace {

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
    const std::string ok = fake_avrdude(args,
                                        "avrdude: Device signature = 0x1e950f (probably m328p)\n"
                                        "avrdude: 30158 bytes of flash verified",
                                        0);
    ShellRun r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --port " + board.pty() + " --hex " + kHex +
                           " --avrdude " + ok);
    CHECK(r.status == 0);
    CHECK(r.out.find("firmware running") != std::string::npos);
    CHECK(r.out.find("reset cause power_on") != std::string::npos);
    std::ifstream a(args);
    std::stringstream got;
    got << a.rdbuf();
    CHECK(got.str() ==
          "-p\natmega328p\n-c\narduino\n-P\n" + board.pty() + "\n-b\n115200\n-D\n-U\nflash:w:" + kHex + ":i\n");

    // The old Nano bootloader's rate is passed through.
    r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --baud 57600 --port " + board.pty() + " --hex " +
                  kHex + " --avrdude " + ok);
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
    const std::string ok =
        fake_avrdude(args, "avrdude: Device signature = 0x1e950f\navrdude: 10 bytes of flash verified", 0);
    const std::string bad_hex = temp_path("bad") + ".hex";
    {
        std::ofstream h(bad_hex);
        h << ":100000000C9434000C9446000C9446000C9446006A\n"  // good record
          << ":10001000FFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFF00\n"  // checksum wrong (should be F0)
          << ":00000001FF\n";
    }
    ShellRun r =
        shell_run(std::string(GAITLAB_CLI_EXE) + " flash --port /dev/null --hex " + bad_hex + " --avrdude " + ok);
    CHECK(r.status == 1);
    CHECK(r.out.find(bad_hex + ":2: checksum mismatch") != std::string::npos);
    std::ifstream none(args);
    CHECK_FALSE(none.good());  // avrdude never ran

    r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --port /dev/null --baud 9600 --hex " + kHex + " --avrdude " +
                  ok);
    CHECK(r.status == 1);
    CHECK(r.out.find("--baud 9600") != std::string::npos);

    const std::string sync = fake_avrdude(args,
                                          "avrdude: stk500_recv(): programmer is not responding\n"
                                          "avrdude: stk500_getsync() attempt 10 of 10: not in sync: resp=0x00",
                                          1);
    r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --port /dev/null --hex " + kHex + " --avrdude " + sync);
    CHECK(r.status == 1);
    CHECK(r.out.find("never reached the bootloader") != std::string::npos);
    CHECK(r.out.find("57600") != std::string::npos);

    const std::string other =
        fake_avrdude(args, "avrdude: Device signature = 0x1e9587\navrdude: 10 bytes of flash verified", 0);
    r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --hex " + kHex + " --avrdude " +
                  other);
    CHECK(r.status == 1);
    CHECK(r.out.find("signature is 1E 95 87, not an ATmega328P's (1E 95 0F)") != std::string::npos);
    for (const auto& f : {ok, sync, other, bad_hex, args}) std::remove(f.c_str());
}

namespace {

// A stand-in avrdude that prints a recorded transcript and exits with `status`.
std::string replay_avrdude(const std::string& args_path, const std::string& name, int status) {
    std::string path = temp_path("avrdude") + ".sh";
    std::ofstream s(path);
    s << "#!/bin/sh\nfor a in \"$@\"; do echo \"$a\"; done > '" << args_path << "'\n"
      << "cat '" << GAITLAB_SOURCE_DIR << "/tests/flash/transcripts/" << name << "' >&2\nexit " << status << "\n";
    s.close();
    chmod(path.c_str(), 0755);
    return path;
}

std::string hex_of_size(size_t n) {
    std::string path = temp_path("big") + ".hex";
    std::ofstream h(path);
    char line[64];
    for (size_t a = 0; a < n; a += 16) {
        const size_t len = std::min<size_t>(16, n - a);
        unsigned sum = unsigned(len + (a >> 8) + (a & 0xFF));
        std::string rec;
        std::snprintf(line, sizeof line, ":%02X%04X00", unsigned(len), unsigned(a));
        rec = line;
        for (size_t i = 0; i < len; ++i) {
            std::snprintf(line, sizeof line, "%02X", unsigned(i));
            rec += line;
            sum += unsigned(i);
        }
        std::snprintf(line, sizeof line, "%02X", (0x100 - (sum & 0xFF)) & 0xFF);
        h << rec << line << "\n";
    }
    h << ":00000001FF\n";
    return path;
}

}  // namespace

TEST_CASE("gaitlab flash takes avrdude 8's output, which has no signature line, as the success it is") {
    const std::string args = temp_path("args") + ".txt";
    const std::string av = replay_avrdude(args, "avrdude-8.0-ok.txt", 0);
    ShellRun r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --hex " + kHex +
                           " --avrdude " + av);
    CHECK(r.status == 0);
    CHECK(r.out.find("written and verified") != std::string::npos);
    CHECK(r.out.find("HELLO") == std::string::npos);  // --no-wait: nothing is awaited
    for (const auto& f : {av, args}) std::remove(f.c_str());
}

TEST_CASE("gaitlab flash reports a verification mismatch by address and quotes avrdude's error, not its sign-off") {
    const std::string args = temp_path("args") + ".txt";
    const std::string av = replay_avrdude(args, "avrdude-7.1-mismatch.txt", 1);
    ShellRun r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --board nano-old --hex " +
                           kHex + " --avrdude " + av);
    CHECK(r.status == 1);
    const std::string last = r.out.substr(r.out.rfind("gaitlab flash: "));
    CHECK(last.find("verification failed: at address 0x7800") != std::string::npos);
    CHECK(last.find("device 0x0c != input 0xe2 at addr 0x7800") != std::string::npos);
    CHECK(last.find("signature") == std::string::npos);
    CHECK(last.find("Thank you") == std::string::npos);
    for (const auto& f : {av, args}) std::remove(f.c_str());
}

TEST_CASE("gaitlab flash refuses an image too large for the Nano's bootloader before avrdude runs") {
    const std::string args = temp_path("args") + ".txt";
    const std::string av = replay_avrdude(args, "avrdude-8.0-ok.txt", 0);
    const std::string big = hex_of_size(31000);
    ShellRun r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --board nano --hex " +
                           big + " --avrdude " + av);
    CHECK(r.status == 1);
    CHECK(r.out.find("reaches byte 31000, beyond the 30720 B") != std::string::npos);
    CHECK_FALSE(std::ifstream(args).good());  // avrdude never ran
    // The same image fits the Uno's optiboot.
    r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --board uno --hex " + big +
                  " --avrdude " + av);
    CHECK(r.status == 0);
    CHECK(std::ifstream(args).good());
    r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --board mega --hex " + big +
                  " --avrdude " + av);
    CHECK(r.status == 1);
    CHECK(r.out.find("--board mega: not one of uno, nano, nano-old") != std::string::npos);
    for (const auto& f : {av, args, big}) std::remove(f.c_str());
}

TEST_CASE(
    "gaitlab flash refuses a zero-length extended address record with its line, and names the missing default image") {
    const std::string args = temp_path("args") + ".txt";
    const std::string av = replay_avrdude(args, "avrdude-8.0-ok.txt", 0);
    const std::string bad = temp_path("short") + ".hex";
    {
        std::ofstream h(bad);
        h << ":100000000C9434000C9446000C9446000C9446006A\n:00000002FE\n:00000001FF\n";
    }
    ShellRun r =
        shell_run(std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --hex " + bad + " --avrdude " + av);
    CHECK(r.status == 1);
    CHECK(r.out.find(bad + ":2: an extended segment address record carries 2 data bytes, this one 0") !=
          std::string::npos);
    CHECK_FALSE(std::ifstream(args).good());
    // Without --hex, from a directory that has no build/avr, with a copy of the program whose
    // neighbourhood has no avr-firmware: the error says how to build the image.
    const std::string dir = temp_path("nohex");
    const std::string copy = dir + "/bin/gaitlab";
    REQUIRE(std::system(("mkdir -p " + dir + "/bin && cp " + std::string(GAITLAB_CLI_EXE) + " " + copy).c_str()) == 0);
    r = shell_run("cd " + dir + " && " + copy + " flash --no-wait --port /dev/null --avrdude " + av);
    CHECK(r.status == 1);
    CHECK(r.out.find("no firmware image") != std::string::npos);
    CHECK(r.out.find("cmake --preset avr && cmake --build build/avr") != std::string::npos);
    CHECK(r.out.find("build/host/avr-firmware/firmware/gaitlab_fw.hex") != std::string::npos);
    // The build's own copy of the program finds the host build's image.
    r = shell_run("cd " + dir + " && " + std::string(GAITLAB_CLI_EXE) + " flash --no-wait --port /dev/null --avrdude " +
                  av);
    CHECK(r.status == 0);
    CHECK(r.out.find("avr-firmware/firmware/gaitlab_fw.hex") != std::string::npos);
    std::system(("rm -rf " + dir).c_str());
    for (const auto& f : {av, args, bad}) std::remove(f.c_str());
}
#endif
