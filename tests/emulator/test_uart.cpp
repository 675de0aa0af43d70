// The emulated UART: bounded rings, line rate in board time, overruns, injected faults.
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "memory_transport.h"
#include "pty_uart.h"

using gl::emu::MemoryTransport;
using gl::emu::PtyUart;
using gl::emu::UartOptions;

TEST_CASE("UART: the TX ring is bounded and write_space tells the truth") {
    MemoryTransport wire;
    PtyUart uart(wire);
    CHECK(uart.write_space() == 256);
    std::vector<uint8_t> frame(300);
    std::iota(frame.begin(), frame.end(), 0);
    CHECK(uart.write(frame.data(), 100) == 100);
    CHECK(uart.write_space() == 156);
    CHECK(uart.write(frame.data() + 100, 200) == 156);
    CHECK(uart.write_space() == 0);
    CHECK(uart.counters().tx_refused == 44);
}

TEST_CASE("UART: bytes leave at 115200 baud in board time") {
    MemoryTransport wire;
    PtyUart uart(wire);
    std::vector<uint8_t> data(256, 0x55);
    REQUIRE(uart.write(data.data(), data.size()) == 256);
    uart.service(0);
    for (uint64_t t = 1000; t <= 10000; t += 1000) uart.service(t);
    // 10 ms at 11520 bytes/s: 115 bytes on the wire, the rest still queued.
    CHECK(wire.host_pending() == 115);
    CHECK(uart.write_space() == 115);
    for (uint64_t t = 11000; t <= 30000; t += 1000) uart.service(t);
    CHECK(wire.host_pending() == 256);
    CHECK(uart.counters().tx_bytes == 256);
}

TEST_CASE("UART: host bytes arrive at line rate and a full RX ring overruns") {
    MemoryTransport wire;
    UartOptions opt;
    opt.rx_capacity = 64;
    PtyUart uart(wire, opt);
    std::vector<uint8_t> data(200);
    std::iota(data.begin(), data.end(), 0);
    wire.host_write(data);
    uart.service(0);
    uart.service(2000);  // 23 bytes of line time
    CHECK(uart.rx_pending() == 23);
    uint8_t buf[256];
    REQUIRE(uart.read(buf, sizeof buf) == 23);
    CHECK(buf[0] == 0);
    CHECK(buf[22] == 22);
    // The firmware stops reading: after 64 the ring is full and later bytes are lost.
    for (uint64_t t = 3000; t <= 20000; t += 1000) uart.service(t);
    CHECK(uart.rx_pending() == 64);
    CHECK(uart.counters().rx_overruns == 200 - 23 - 64);
    REQUIRE(uart.read(buf, sizeof buf) == 64);
    CHECK(buf[0] == 23);
}

TEST_CASE("UART: injected drops and corruption are reproducible per seed") {
    auto run = [](double drop, double corrupt, uint64_t seed) {
        MemoryTransport wire;
        UartOptions opt;
        opt.baud = 0;  // ideal wire: only the faults act
        opt.rx_faults = {drop, corrupt, seed};
        PtyUart uart(wire, opt);
        std::vector<uint8_t> data(1000, 0xA5);
        wire.host_write(data);
        std::vector<uint8_t> got;
        for (int i = 0; i < 10; ++i) {
            uart.service(static_cast<uint64_t>(i) * 1000);
            uint8_t buf[256];
            const size_t n = uart.read(buf, sizeof buf);
            got.insert(got.end(), buf, buf + n);
        }
        return got;
    };
    const auto clean = run(0.0, 0.0, 1);
    CHECK(clean.size() == 1000);
    const auto dropped = run(0.1, 0.0, 7);
    CHECK(dropped.size() > 850);
    CHECK(dropped.size() < 950);
    const auto corrupted = run(0.0, 0.05, 7);
    REQUIRE(corrupted.size() == 1000);
    const auto bad = std::count_if(corrupted.begin(), corrupted.end(), [](uint8_t b) { return b != 0xA5; });
    CHECK(bad > 25);
    CHECK(bad < 80);
    CHECK(run(0.1, 0.05, 7) == run(0.1, 0.05, 7));
    CHECK(run(0.1, 0.05, 7) != run(0.1, 0.05, 8));
}
