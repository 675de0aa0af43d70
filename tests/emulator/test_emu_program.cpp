// The gaitlab-emu program itself: pty path on the first line, stepped clock over stdin,
// EEPROM file across runs, symlink, clean exit on SIGTERM/SIGINT.
#include <doctest/doctest.h>

#include <filesystem>

#include "emu_port.h"
#include "emu_process.h"
#include "pty_helpers.h"
#include "stepped_host.h"

using namespace gl;
using emu_test::EmuProcess;

namespace {

// Reads the HELLO of one boot of the emulator program.
proto::HelloBody boot_hello(EmuProcess& emu, int fd) {
    emu_test::SteppedHost c = emu_test::stepped_host(emu, fd);
    proto::Frame f;
    REQUIRE(c.wait_type(proto::kHello, 200000, &f));
    proto::HelloBody h{};
    REQUIRE(proto::decode(f, h));
    // And it answers commands.
    proto::Frame cmd, reply;
    REQUIRE(proto::encode_empty(proto::kHelloRequest, cmd, 7));
    REQUIRE(c.command(cmd, &reply));
    CHECK(reply.type == proto::kAck);
    return h;
}

}  // namespace

TEST_CASE("gaitlab-emu: stepped clock, pty, symlink, SIGTERM") {
    const std::filesystem::path link =
        std::filesystem::temp_directory_path() / ("gaitlab_emu_prog_" + std::to_string(::getpid()));
    std::filesystem::remove(link);
    EmuProcess emu({"--stepped", "--reset-cause", "external", "--symlink", link.string()});
    REQUIRE(emu.started());
    const std::string path = emu.read_line();
    REQUIRE(path.rfind("/dev/pts/", 0) == 0);
    CHECK(std::filesystem::read_symlink(link).string() == path);

    // Board time stands still until we step it: open the port first, so the boot HELLO
    // (queued at t = 0, on the wire during the first steps) has a listener.
    const int fd = emu_test::open_serial(link.string());
    REQUIRE(fd >= 0);
    CHECK(emu.step(1000) == "t 1000");
    CHECK(emu.step(24000) == "t 25000");
    emu.write_line("bogus");
    CHECK(emu.read_line().rfind("error stdin line 'bogus'", 0) == 0);
    const proto::HelloBody h = boot_hello(emu, fd);
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::external));
    ::close(fd);

    // Nobody listening for a while: the output is drained, the port stays usable.
    const std::string before = emu.step(0);
    REQUIRE(before.rfind("t ", 0) == 0);
    const uint64_t t0 = std::stoull(before.substr(2));
    CHECK(emu.step(500000) == "t " + std::to_string(t0 + 500000));
    const int fd2 = emu_test::open_serial(path);
    REQUIRE(fd2 >= 0);
    emu_test::SteppedHost c = emu_test::stepped_host(emu, fd2);
    proto::Frame cmd, reply;
    REQUIRE(proto::encode_empty(proto::kGetStatus, cmd, 9));
    REQUIRE(c.command(cmd, &reply));
    proto::StatusWire st{};
    REQUIRE(proto::decode_ack(reply, st));
    CHECK(uint32_t(st.uptime_ms) >= (t0 + 500000) / 1000);
    ::close(fd2);

    CHECK(emu.stop(SIGTERM) == 0);
    CHECK_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
}

TEST_CASE("gaitlab-emu: the EEPROM file carries the boot counter across runs") {
    const std::filesystem::path eeprom =
        std::filesystem::temp_directory_path() / ("gaitlab_emu_prog_" + std::to_string(::getpid()) + ".eeprom");
    std::filesystem::remove(eeprom);
    uint16_t counters[2] = {};
    for (int run = 0; run < 2; ++run) {
        EmuProcess emu({"--stepped", "--eeprom", eeprom.string()});
        const int fd = emu_test::open_emu_port(emu);
        counters[run] = boot_hello(emu, fd).boot_counter;
        ::close(fd);
        CHECK(emu.stop(SIGINT) == 0);
    }
    CHECK(std::filesystem::file_size(eeprom) == 1024);
    CHECK(counters[1] == counters[0] + 1);
    std::filesystem::remove(eeprom);
}

TEST_CASE("gaitlab-emu: realtime mode serves the pty and stops on SIGTERM") {
    EmuProcess emu({"--no-ina219"});
    const int fd = emu_test::open_emu_port(emu);
    // Real time: let the board run while we ask it who it is (generous timeout: a loaded box).
    emu_test::SteppedHost c([fd](const std::vector<uint8_t>& b) { emu_test::write_all(fd, b); },
                            [fd] { return emu_test::read_available(fd, 20); },
                            [](uint64_t us) { ::usleep(static_cast<useconds_t>(us)); });
    proto::Frame cmd, reply;
    REQUIRE(proto::encode_empty(proto::kHelloRequest, cmd, 3));
    REQUIRE(c.command(cmd, &reply, 3000000));
    proto::HelloBody h{};
    REQUIRE(proto::decode_ack(reply, h));
    CHECK((h.flags & proto::kHelloFlagCurrentSensorOk) == 0);
    ::close(fd);
    CHECK(emu.stop(SIGTERM) == 0);
}

TEST_CASE("gaitlab-emu: bad options are refused") {
    EmuProcess emu({"--reset-cause", "cold"});
    REQUIRE(emu.started());
    CHECK(emu.read_line(5000).empty());  // no pty path: it did not start
    CHECK(emu.stop(0) != 0);
}
