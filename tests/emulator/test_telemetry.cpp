// The telemetry schedule on the emulator's stepped clock, through the gaitlab-emu program and
// its pty as a host sees it: frames every period on average, whatever the period.
#include <doctest/doctest.h>

#include <initializer_list>
#include <vector>

#include "emu_port.h"
#include "emu_process.h"
#include "pty_helpers.h"
#include "stepped_host.h"

using namespace gl;
using emu_test::EmuProcess;

TEST_CASE("gaitlab-emu: TELEMETRY every telemetry_period_ms on average over 200 frames, within a tick each") {
    for (uint16_t period_ms : {50, 100, 25}) {
        CAPTURE(period_ms);
        EmuProcess emu({"--stepped"});
        const int fd = emu_test::open_emu_port(emu);
        emu_test::SteppedHost c = emu_test::stepped_host(emu, fd, 5);
        proto::Frame cmd, reply;
        REQUIRE(proto::encode(proto::LinkConfigWire{500, period_ms}, cmd, 1));
        REQUIRE(c.command(cmd, &reply));
        REQUIRE(reply.type == proto::kAck);
        c.frames().clear();
        // 205 periods of board time, in steps of 20 ms (the frames' own t_ms tell the times).
        const uint64_t total_us = 205ull * period_ms * 1000;
        for (uint64_t t = 0; t < total_us; t += 20000)
            c.wait_for([](const proto::Frame&) { return false; }, 0, nullptr, 20000);
        std::vector<uint32_t> t_ms;
        for (const proto::Frame& f : c.frames()) {
            proto::TelemetryWire w{};
            if (proto::decode(f, w)) t_ms.push_back(w.t_ms);
        }
        REQUIRE(t_ms.size() >= 200);
        const double mean = double(t_ms.back() - t_ms.front()) / double(t_ms.size() - 1);
        MESSAGE("period " << period_ms << " ms: " << t_ms.size() << " frames, mean interval " << mean << " ms");
        CHECK(mean == doctest::Approx(period_ms).epsilon(0.1 / period_ms));  // within 0.1 ms
        for (size_t i = 1; i < t_ms.size(); ++i) {
            const int d = int(t_ms[i] - t_ms[i - 1]);
            CAPTURE(i);
            CHECK(d >= int(period_ms) - 10);  // one 10 ms tick either way at most (t_ms is whole ms)
            CHECK(d <= int(period_ms) + 10);
        }
        ::close(fd);
        CHECK(emu.stop(SIGTERM) == 0);
    }
}
