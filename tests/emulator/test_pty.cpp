// The pseudo-terminal transport: bytes both ways through a real pty, host closing and
// reopening the port, backlog drained while nobody listens.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <numeric>

#include "pseudo_terminal.h"
#include "pty_helpers.h"
#include "pty_uart.h"

using gl::emu::PseudoTerminal;
using gl::emu::PtyUart;

namespace {
std::vector<uint8_t> drain_uart(PtyUart& uart, PseudoTerminal&, uint64_t& t, int rounds) {
    std::vector<uint8_t> got;
    for (int i = 0; i < rounds; ++i) {
        t += 1000;
        uart.service(t);
        uint8_t buf[256];
        const size_t n = uart.read(buf, sizeof buf);
        got.insert(got.end(), buf, buf + n);
        if (n == 0) ::usleep(200);
    }
    return got;
}
}  // namespace

TEST_CASE("pty: round trip host -> PtyUart -> host") {
    PseudoTerminal pty;
    REQUIRE(pty.slave_path().rfind("/dev/pts/", 0) == 0);
    PtyUart uart(pty);
    uint64_t t = 0;
    uart.service(t);

    const int fd = emu_test::open_serial(pty.slave_path());
    REQUIRE(fd >= 0);
    std::vector<uint8_t> msg(100);
    std::iota(msg.begin(), msg.end(), 0);
    msg[10] = '\n';  // raw mode: no line discipline may touch these
    msg[11] = 0x03;  // ^C
    msg[12] = 0x04;  // ^D
    msg[13] = '\r';
    emu_test::write_all(fd, msg);
    const auto got = drain_uart(uart, pty, t, 40);
    CHECK(got == msg);
    CHECK(pty.listeners() == 1);

    std::vector<uint8_t> reply(200);
    std::iota(reply.begin(), reply.end(), 50);
    REQUIRE(uart.write(reply.data(), reply.size()) == 200);
    std::vector<uint8_t> back;
    for (int i = 0; i < 40 && back.size() < reply.size(); ++i) {
        t += 1000;
        uart.service(t);
        const auto chunk = emu_test::read_available(fd, 5);
        back.insert(back.end(), chunk.begin(), chunk.end());
    }
    CHECK(back == reply);
    ::close(fd);
}

TEST_CASE("pty: the host may close and reopen and gets no stale output") {
    PseudoTerminal pty;
    PtyUart uart(pty);
    uint64_t t = 0;
    uart.service(t);

    int fd = emu_test::open_serial(pty.slave_path());
    REQUIRE(fd >= 0);
    uart.service(t += 1000);
    CHECK(pty.listeners() == 1);
    ::close(fd);
    uart.service(t += 1000);
    CHECK(pty.listeners() == 0);

    // The board talks to nobody: its bytes are drained, not piled up for the next host.
    std::vector<uint8_t> stale(uart.write_space(), 0xEE);  // a whole TX ring's worth each time
    for (int i = 0; i < 20; ++i) {
        uart.write(stale.data(), uart.write_space());
        uart.service(t += 10000);
    }
    for (int i = 0; i < 5; ++i) uart.service(t += 10000);  // the TX ring empties onto the wire
    CHECK(uart.tx_pending() == 0);
    CHECK(pty.drained_bytes() > 2000);

    fd = emu_test::open_serial(pty.slave_path());
    REQUIRE(fd >= 0);
    uart.service(t += 1000);
    CHECK(pty.listeners() == 1);
    CHECK(emu_test::read_available(fd, 20).empty());
    const std::vector<uint8_t> fresh{'h', 'i'};
    uart.write(fresh.data(), fresh.size());
    uart.service(t += 1000);
    CHECK(emu_test::read_available(fd, 200) == fresh);
    // And the other way after the reopen.
    emu_test::write_all(fd, {1, 2, 3});
    CHECK(drain_uart(uart, pty, t, 20) == std::vector<uint8_t>{1, 2, 3});
    ::close(fd);
}

TEST_CASE("pty: symlink is made and removed") {
    const std::filesystem::path link =
        std::filesystem::temp_directory_path() / ("gaitlab_emu_link_" + std::to_string(::getpid()));
    std::filesystem::remove(link);
    {
        PseudoTerminal pty(link.string());
        REQUIRE(std::filesystem::is_symlink(link));
        CHECK(std::filesystem::read_symlink(link).string() == pty.slave_path());
        const int fd = emu_test::open_serial(link.string());
        CHECK(fd >= 0);
        ::close(fd);
    }
    CHECK_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));

    // A regular file in the way is not clobbered.
    { std::ofstream(link) << "keep me"; }
    CHECK_THROWS_WITH_AS(PseudoTerminal(link.string()), doctest::Contains("not a symlink"), std::runtime_error);
    CHECK(std::filesystem::is_regular_file(link));
    std::filesystem::remove(link);
}
