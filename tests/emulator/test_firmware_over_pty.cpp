// The real firmware on the emulated board, driven from its first HELLO to TRIAL_DONE over a real
// pseudo-terminal opened like a serial port, in stepped board time.
#include <doctest/doctest.h>

#include <sys/ioctl.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "core/firmware.h"
#include "emulated_board.h"
#include "pseudo_terminal.h"
#include "pty_helpers.h"
#include "stepped_host.h"

using namespace gl;
using emu_test::SteppedHost;

namespace {

// The kernel moves pty bytes asynchronously (a workqueue), so a loaded machine may deliver
// them late. PtyBoard waits, in wall time, until every byte that crossed the emulated wire
// has arrived, which keeps the stepped test deterministic.
struct PtyBoard {
    std::shared_ptr<emu::PseudoTerminal> pty = std::make_shared<emu::PseudoTerminal>();
    emu::EmulatedBoard board;
    int fd = -1;
    uint64_t received = 0;
    SteppedHost client;

    explicit PtyBoard(const emu::EmulatorOptions& opt)
        : board(opt, pty),
          fd(emu_test::open_serial(pty->slave_path())),
          client([this](const std::vector<uint8_t>& b) { send(b); }, [this] { return receive(); },
                 [this](uint64_t us) { board.advance_us(us); }) {
        REQUIRE(fd >= 0);
    }
    ~PtyBoard() { ::close(fd); }

    static int pending(int f) {
        int n = 0;
        ::ioctl(f, FIONREAD, &n);
        return n;
    }
    void send(const std::vector<uint8_t>& b) {
        const int before = pending(pty->master_fd());
        emu_test::write_all(fd, b);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (pending(pty->master_fd()) < before + static_cast<int>(b.size()) &&
               std::chrono::steady_clock::now() < deadline)
            ::usleep(100);
    }
    std::vector<uint8_t> receive() {
        const auto& k = board.uart().counters();
        const uint64_t expected = k.tx_bytes - k.tx_lost - pty->drained_bytes();
        std::vector<uint8_t> out;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (received < expected && std::chrono::steady_clock::now() < deadline) {
            const auto chunk = emu_test::read_available(fd, 10);
            received += chunk.size();
            out.insert(out.end(), chunk.begin(), chunk.end());
        }
        return out;
    }
};

proto::Frame empty_cmd(uint8_t type, uint8_t seq) {
    proto::Frame f;
    REQUIRE(proto::encode_empty(type, f, seq));
    return f;
}

}  // namespace

TEST_CASE("firmware over pty: HELLO at boot, HELLO_REQUEST, SET_GAIT, START_TRIAL, telemetry, TRIAL_DONE") {
    emu::EmulatorOptions opt;
    opt.power.seed = 3;
    PtyBoard s(opt);
    SteppedHost& c = s.client;

    proto::Frame f;
    REQUIRE(c.wait_type(proto::kHello, 100000, &f));
    proto::HelloBody hello{};
    REQUIRE(proto::decode(f, hello));
    CHECK(hello.proto_major == proto::kProtocolMajor);
    CHECK(hello.reset_cause == static_cast<uint8_t>(proto::ResetCause::power_on));
    CHECK((hello.flags & proto::kHelloFlagCurrentSensorOk) != 0);
    CHECK((hello.flags & proto::kHelloFlagCalibrationDefaults) != 0);  // blank EEPROM

    REQUIRE(c.command(empty_cmd(proto::kHelloRequest, c.next_seq()), &f));
    proto::HelloBody again{};
    REQUIRE(proto::decode_ack(f, again));
    CHECK(uint16_t(again.boot_counter) == uint16_t(hello.boot_counter));

    proto::Frame cmd;
    REQUIRE(proto::encode(gl::proto::paper_active_gait_wire(), cmd, c.next_seq()));
    REQUIRE(c.command(cmd, &f));
    REQUIRE(f.type == proto::kAck);

    const uint16_t cycles = 2;
    REQUIRE(proto::encode(proto::StartTrialWire{cycles, 1}, cmd, c.next_seq()));
    c.frames().clear();
    REQUIRE(c.command(cmd, &f));
    REQUIRE(f.type == proto::kAck);
    const uint64_t start_us = s.board.now_us();
    REQUIRE(s.board.firmware() != nullptr);
    CHECK(s.board.firmware()->state() == proto::DeviceState::running_trial);

    // Keep the link alive (failsafe 500 ms) with a status request every 200 ms of board time.
    proto::Frame done;
    bool finished = false;
    for (int i = 0; i < 15 && !finished; ++i) {
        c.send_frame(empty_cmd(proto::kGetStatus, c.next_seq()));
        finished = c.wait_type(proto::kTrialDone, 200000, &done);
    }
    REQUIRE(finished);
    const uint64_t trial_us = s.board.now_us() - start_us;
    CHECK(trial_us >= cycles * 790000ull);
    CHECK(trial_us < cycles * 790000ull + 100000);

    proto::TrialDoneWire result{};
    REQUIRE(proto::decode(done, result));
    CHECK(result.end_reason == static_cast<uint8_t>(proto::EndReason::completed));
    CHECK(uint16_t(result.cycles_done) == cycles);
    CHECK(uint32_t(result.duration_ms) == doctest::Approx(1580).epsilon(0.02));
    CHECK(uint16_t(result.samples) >= 150);  // >= 100 Hz sampling over 1.58 s
    CHECK(int32_t(result.charge_uas) > 0);
    CHECK(int32_t(result.energy_uj) > 0);
    // Idle 120 mA alone over 1.58 s is 190 mA*s; moving servos add to it; an energy of
    // roughly 5 V * charge.
    CHECK(int32_t(result.charge_uas) > 190000);
    CHECK(int32_t(result.energy_uj) == doctest::Approx(result.charge_uas * 4.95).epsilon(0.05));

    int telemetry = 0, running = 0;
    bool servos_moved = false;
    for (const proto::Frame& t : c.frames()) {
        proto::TelemetryWire tw{};
        if (t.type != proto::kTelemetry || !proto::decode(t, tw)) continue;
        ++telemetry;
        if (tw.state == static_cast<uint8_t>(proto::DeviceState::running_trial)) ++running;
        if (tw.servo_us[0] != 0) servos_moved = true;
        // The sag is 0.15 ohm times the current: 120 mA idle plus up to 258 mA per servo at full
        // speed, which the shafts reach in bursts after each 20 ms frame's new command; all nine
        // flat out at once would be 4.63 V. (Sampled at 100 Hz, between and right after frames.)
        CHECK(uint16_t(tw.bus_mv) > 4700);
        CHECK(uint16_t(tw.bus_mv) < 5010);
    }
    CHECK(telemetry >= 28);  // every 50 ms over 1.58 s
    CHECK(running >= 25);
    CHECK(servos_moved);
    // The shaft model followed the commands: some servo is away from its 90 deg rest.
    bool shaft_moved = false;
    for (uint8_t ch = 0; ch < 8; ++ch) shaft_moved |= std::abs(s.board.servos().angle_deg(ch) - 90.0f) > 5.0f;
    CHECK(shaft_moved);
}

TEST_CASE("firmware over pty: the firmware recovers after random garbage on the line") {
    PtyBoard s(emu::EmulatorOptions{});
    SteppedHost& c = s.client;
    REQUIRE(c.wait_type(proto::kHello, 100000));

    std::mt19937 rng(12345);
    for (int burst = 0; burst < 5; ++burst) {
        std::vector<uint8_t> junk(200);
        for (auto& b : junk) b = static_cast<uint8_t>(rng());
        c.send_raw(junk);
        c.step(30000);
        // A delimiter flushes any partial frame, then a real command must get its answer.
        c.send_raw({0x00});
        proto::Frame f;
        REQUIRE(c.command(empty_cmd(proto::kHelloRequest, c.next_seq()), &f));
        CHECK(f.type == proto::kAck);
    }
    proto::Frame st;
    REQUIRE(c.command(empty_cmd(proto::kGetStatus, c.next_seq()), &st));
    proto::StatusWire status{};
    REQUIRE(proto::decode_ack(st, status));
    CHECK(uint16_t(status.rx_frames_bad) > 0);
    CHECK(uint16_t(status.rx_frames_ok) >= 6);
}

TEST_CASE("firmware over pty: lossy line (1% drops, 1% corruption): retransmitted commands still get through") {
    emu::EmulatorOptions opt;
    opt.uart.rx_faults = {0.01, 0.01, 99};
    PtyBoard s(opt);
    SteppedHost& c = s.client;
    REQUIRE(c.wait_type(proto::kHello, 100000));
    int answered = 0;
    for (int i = 0; i < 30; ++i) {
        const proto::Frame cmd = empty_cmd(proto::kHelloRequest, c.next_seq());
        proto::Frame f;
        for (int attempt = 0; attempt < 5; ++attempt) {
            if (c.command(cmd, &f, 50000)) {
                ++answered;
                break;
            }
        }
    }
    CHECK(answered == 30);
    CHECK(s.board.uart().counters().rx_bytes > 0);
}

TEST_CASE("firmware over pty: without an INA219 HELLO says so and a trial cannot run blind") {
    emu::EmulatorOptions opt;
    opt.ina219_present = false;
    PtyBoard s(opt);
    SteppedHost& c = s.client;
    proto::Frame f;
    REQUIRE(c.wait_type(proto::kHello, 100000, &f));
    proto::HelloBody hello{};
    REQUIRE(proto::decode(f, hello));
    CHECK((hello.flags & proto::kHelloFlagCurrentSensorOk) == 0);
    auto is_sensor_missing = [](const proto::Frame& e) {
        proto::EventWire ev{};
        return proto::decode(e, ev) && ev.code == static_cast<uint8_t>(proto::EventCode::sensor_missing);
    };
    // The EVENT follows HELLO at boot (it may already have arrived with it).
    const bool seen =
        std::any_of(c.frames().begin(), c.frames().end(), is_sensor_missing) || c.wait_for(is_sensor_missing, 50000);
    CHECK(seen);

    // A trial needs the sensor: with a valid gait it is refused or ends at once, never runs blind.
    proto::Frame cmd;
    REQUIRE(proto::encode(gl::proto::paper_active_gait_wire(), cmd, c.next_seq()));
    REQUIRE(c.command(cmd, &f));
    REQUIRE(f.type == proto::kAck);
    REQUIRE(proto::encode(proto::StartTrialWire{2, 1}, cmd, c.next_seq()));
    REQUIRE(c.command(cmd, &f));
    if (f.type == proto::kAck) {
        proto::Frame done;
        REQUIRE(c.wait_type(proto::kTrialDone, 100000, &done));
        proto::TrialDoneWire r{};
        REQUIRE(proto::decode(done, r));
        CHECK(r.end_reason == static_cast<uint8_t>(proto::EndReason::sensor_missing));
    } else {
        CHECK(f.type == proto::kNack);
    }
}
