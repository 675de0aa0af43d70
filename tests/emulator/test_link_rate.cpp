// The emulated line honest about its rate: host bytes enter the firmware's receive ring no faster
// than 115200 baud allows, the rest wait on the host's side, so a sustained stream loses
// nothing; what the ring still cannot take is counted and reaches the host as EVENT rx_overrun.
#include <doctest/doctest.h>

#include <chrono>
#include <csignal>
#include <numeric>
#include <set>
#include <vector>

#include "core/firmware.h"
#include "emu_port.h"
#include "emu_process.h"
#include "emulated_board.h"
#include "memory_transport.h"
#include "pty_helpers.h"
#include "pty_uart.h"
#include "stepped_host.h"

using namespace gl;
using emu_test::EmuProcess;
using emu_test::SteppedHost;

namespace {

// n SET_LINK_CONFIG commands (seq 1..n, wrapping past 255), back to back with their flush bytes:
// 11 bytes each on the wire, answered by an 8-byte ACK, so the replies keep up with the line.
std::vector<uint8_t> command_stream(int n) {
    std::vector<uint8_t> out;
    for (int i = 0; i < n; ++i) {
        proto::Frame f;
        REQUIRE(proto::encode(proto::LinkConfigWire{500, 0}, f, static_cast<uint8_t>(1 + i)));
        uint8_t buf[proto::kMaxEncodedFrame];
        const size_t k = proto::encode_frame(f, buf, sizeof buf);
        REQUIRE(k > 0);
        out.push_back(0);
        out.insert(out.end(), buf, buf + k);
    }
    return out;
}

// ACKs of SET_LINK_CONFIG among the frames, in order of arrival.
int acks_of_link_config(const std::vector<proto::Frame>& frames) {
    int n = 0;
    for (const proto::Frame& f : frames)
        n += f.type == proto::kAck && f.len >= 1 && f.payload[0] == proto::kSetLinkConfig;
    return n;
}

// The real firmware, but with a main loop that can be held (a long blocking call): while held,
// neither poll() nor tick() runs, and nobody reads the receive ring.
class HeldFirmware final : public emu::FirmwareInstance {
public:
    HeldFirmware(const hal::Board& b, const bool& held) : fw_(b), held_(held) {}
    void begin() override { fw_.begin(); }
    void poll() override {
        if (!held_) fw_.poll();
    }
    void tick(bool frame_start) override {
        if (!held_) fw_.tick(frame_start);
    }
    const Firmware* real() const override { return &fw_; }

private:
    Firmware fw_;
    const bool& held_;
};

}  // namespace

TEST_CASE("UART: a pause of the host longer than max_service_gap_us counts as that much line time at most") {
    emu::MemoryTransport wire;
    emu::UartOptions opt;
    emu::PtyUart uart(wire, opt);
    std::vector<uint8_t> data(2000, 0x5A);
    wire.host_write(data);
    uart.service(0);
    uart.service(1000);
    uint8_t buf[512];
    size_t got = uart.read(buf, sizeof buf);
    CHECK(got == 11);
    // The emulator was not run for 80 ms (a stalled process): 921 bytes of line time, but the
    // board's loop did not run either. At most 10 ms of line time (115 bytes) come in, the rest
    // wait on the host's side; nothing is lost.
    uart.service(81000);
    const size_t burst = uart.rx_pending();
    CHECK(burst >= 115);
    CHECK(burst <= 115 + 12);  // and the ~1 ms carried over
    got += uart.read(buf, sizeof buf);
    for (uint64_t t = 82000; got < data.size(); t += 1000) {
        uart.service(t);
        got += uart.read(buf, sizeof buf);
        REQUIRE(t < 400000);
    }
    CHECK(got == data.size());
    CHECK(uart.counters().rx_overruns == 0);
    CHECK(uart.take_rx_lost() == 0);
}

TEST_CASE("UART: take_rx_lost reports the bytes a full ring lost since the last call, saturating at 65535") {
    emu::MemoryTransport wire;
    emu::UartOptions opt;
    opt.rx_capacity = 16;
    opt.baud = 0;  // ideal wire: everything waiting arrives at the next service
    emu::PtyUart uart(wire, opt);
    wire.host_write(std::vector<uint8_t>(16, 1));
    uart.service(0);
    CHECK(uart.take_rx_lost() == 0);
    // An ideal wire never overruns: it brings only what fits. At line rate it does.
    emu::UartOptions line;
    line.rx_capacity = 16;
    emu::PtyUart uart2(wire, line);
    wire.host_write(std::vector<uint8_t>(100, 2));
    uart2.service(0);
    for (uint64_t t = 1000; t <= 10000; t += 1000) uart2.service(t);  // nobody reads: 115 arrive
    const uint16_t lost = uart2.take_rx_lost();
    CHECK(lost == 100 - 16);
    CHECK(uart2.counters().rx_overruns == 100 - 16);
    CHECK(uart2.take_rx_lost() == 0);  // counted once
    // 70000 lost between two takes: reported as 65535.
    emu::UartOptions fast;
    fast.rx_capacity = 1;
    fast.baud = 100000000;  // 10 MB/s
    fast.max_service_gap_us = 100000;
    emu::PtyUart uart3(wire, fast);
    wire.host_write(std::vector<uint8_t>(70001, 3));
    uart3.service(0);
    uart3.service(10000);
    CHECK(uart3.counters().rx_overruns == 70000);
    CHECK(uart3.take_rx_lost() == 65535);
    CHECK(uart3.take_rx_lost() == 0);
}

TEST_CASE(
    "in-process: bytes that find the receive ring full (a held main loop) come back as EVENT rx_overrun with their count") {
    bool held = false;
    emu::EmulatorOptions opt;
    emu::EmulatedBoard board(opt, nullptr,
                             [&held](const hal::Board& b) { return std::make_unique<HeldFirmware>(b, held); });
    SteppedHost c([&board](const std::vector<uint8_t>& v) { board.host_link()->host_write(v); },
                  [&board] { return board.host_link()->host_read(); }, [&board](uint64_t us) { board.advance_us(us); });
    REQUIRE(c.wait_type(proto::kHello, 100000));
    board.advance_us(200000);
    const uint64_t ring = opt.uart.rx_capacity;
    // The main loop held for 60 ms while the host sends 400 flush bytes (0x00, harmless): in
    // 35 ms the line brings them all, the ring keeps 256, the other 144 are lost.
    held = true;
    c.send_raw(std::vector<uint8_t>(400, 0));
    board.advance_us(60000);
    CHECK(board.uart().rx_pending() == ring);
    CHECK(board.uart().counters().rx_overruns == 400 - ring);
    held = false;
    c.frames().clear();
    proto::Frame ev;
    REQUIRE(c.wait_for(
        [](const proto::Frame& f) {
            proto::EventWire e{};
            return proto::decode(f, e) && e.code == static_cast<uint8_t>(proto::EventCode::rx_overrun);
        },
        150000, &ev, 1000));
    proto::EventWire e{};
    REQUIRE(proto::decode(ev, e));
    CHECK(uint16_t(e.value) == 400 - ring);
    // Reported once: nothing more is lost, no second EVENT.
    board.advance_us(500000);
    c.wait_for([](const proto::Frame&) { return false; }, 0);
    int events = 0;
    for (const proto::Frame& f : c.frames()) {
        proto::EventWire x{};
        events += proto::decode(f, x) && x.code == static_cast<uint8_t>(proto::EventCode::rx_overrun);
    }
    CHECK(events == 1);
    proto::Frame ping, reply;
    REQUIRE(proto::encode(proto::PingWire{}, ping, 77));
    CHECK(c.command(ping, &reply));  // and the link works on
}

TEST_CASE("gaitlab-emu: 600 back-to-back commands through the pty at 115200 baud are all answered") {
    EmuProcess emu({"--stepped"});
    const int fd = emu_test::open_emu_port(emu);
    emu_test::FrameLog log;
    std::vector<proto::Frame>& frames = log.frames;
    auto collect = [&] { log.collect(fd, 0); };
    for (int i = 0; i < 40 && frames.empty(); ++i) {  // the boot HELLO
        emu.step(5000);
        collect();
    }
    REQUIRE(!frames.empty());
    // 6600 bytes: more than the pty holds, so they are written while the board runs.
    const std::vector<uint8_t> stream = command_stream(600);
    size_t sent = 0;
    uint64_t board_us = 0;
    while (acks_of_link_config(frames) < 600 && board_us < 2000000) {
        if (sent < stream.size()) {
            const ssize_t n = ::write(fd, stream.data() + sent, stream.size() - sent);
            if (n > 0) sent += static_cast<size_t>(n);
        }
        emu.step(5000);
        board_us += 5000;
        collect();
    }
    CHECK(sent == stream.size());
    CHECK(acks_of_link_config(frames) == 600);
    // 6600 bytes at 11.52 per ms: the line's own time.
    CHECK(board_us >= 570000);
    ::close(fd);
    CHECK(emu.stop(SIGTERM) == 0);
}

TEST_CASE(
    "gaitlab-emu in real time: 600 back-to-back commands are all answered though the emulator is stalled mid-stream") {
    EmuProcess emu({});
    const int fd = emu_test::open_emu_port(emu);
    emu_test::FrameLog log;
    std::vector<proto::Frame>& frames = log.frames;
    auto collect = [&] { log.collect(fd, 10); };
    // The board running first: its boot HELLO.
    const auto boot = std::chrono::steady_clock::now();
    while (frames.empty() && std::chrono::steady_clock::now() - boot < std::chrono::seconds(5)) collect();
    REQUIRE(!frames.empty());
    const std::vector<uint8_t> stream = command_stream(600);
    size_t sent = 0;
    bool stalled = false;
    const auto t0 = std::chrono::steady_clock::now();
    // Generous: the line alone needs 0.57 s, a loaded machine runs the emulator late.
    while (acks_of_link_config(frames) < 600 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
        if (sent < stream.size()) {
            const ssize_t n = ::write(fd, stream.data() + sent, stream.size() - sent);
            if (n > 0) sent += static_cast<size_t>(n);
        }
        // Once, with thousands of bytes still waiting in the pty: the host stops the emulator
        // process for 60 ms (as a loaded machine does now and then). That is board time in
        // which its loop did not run: the bytes must wait, not pour into the ring at once.
        if (!stalled && sent >= 4000) {
            stalled = true;
            emu.signal(SIGSTOP);
            ::usleep(60000);
            emu.signal(SIGCONT);
        }
        collect();
    }
    CHECK(stalled);
    CHECK(sent == stream.size());
    CHECK(acks_of_link_config(frames) == 600);
    ::close(fd);
    CHECK(emu.stop(SIGTERM) == 0);
}
