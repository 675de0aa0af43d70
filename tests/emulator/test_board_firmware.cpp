// The real firmware on in-process boards (MemoryTransport), as the twin and the trainer use it.
#include <doctest/doctest.h>

#include <algorithm>

#include "core/firmware.h"
#include "emulated_board.h"
#include "stepped_host.h"

using namespace gl;
using emu_test::SteppedHost;

namespace {

SteppedHost client_for(emu::EmulatedBoard& b) {
    return SteppedHost([&b](const std::vector<uint8_t>& v) { b.host_link()->host_write(v); },
                       [&b] { return b.host_link()->host_read(); }, [&b](uint64_t us) { b.advance_us(us); });
}

proto::HelloBody hello_of(SteppedHost& c) {
    proto::Frame f;
    REQUIRE(c.wait_type(proto::kHello, 100000, &f));
    proto::HelloBody h{};
    REQUIRE(proto::decode(f, h));
    return h;
}

}  // namespace

TEST_CASE("in-process: an armed watchdog never bites a healthy firmware and a watchdog reset is reported") {
    emu::EmulatorOptions opt;
    opt.watchdog_timeout_us = 250000;
    emu::EmulatedBoard board(opt);
    SteppedHost c = client_for(board);
    const proto::HelloBody first = hello_of(c);
    board.advance_us(3000000);
    CHECK(board.resets() == 0);
    CHECK(board.ticks() >= 300);
    CHECK(board.system().kicks() == board.ticks());  // one kick per completed tick, none from poll()

    c.frames().clear();
    board.reset(hal::ResetCause::watchdog);
    const proto::HelloBody second = hello_of(c);
    CHECK(second.reset_cause == static_cast<uint8_t>(proto::ResetCause::watchdog));
    CHECK(second.boot_counter == first.boot_counter + 1);  // same EEPROM across the reset
    const bool event =
        std::any_of(c.frames().begin(), c.frames().end(),
                    [](const proto::Frame& f) {
                        proto::EventWire e{};
                        return proto::decode(f, e) && e.code == static_cast<uint8_t>(proto::EventCode::watchdog_reset);
                    }) ||
        c.wait_for(
            [](const proto::Frame& f) {
                proto::EventWire e{};
                return proto::decode(f, e) && e.code == static_cast<uint8_t>(proto::EventCode::watchdog_reset);
            },
            50000);
    CHECK(event);
}

TEST_CASE("in-process: two boards in one process are independent") {
    emu::EmulatorOptions a_opt, b_opt;
    b_opt.reset_cause = hal::ResetCause::brown_out;
    b_opt.ina219_present = false;
    emu::EmulatedBoard a(a_opt), b(b_opt);
    SteppedHost ca = client_for(a), cb = client_for(b);
    const proto::HelloBody ha = hello_of(ca);
    const proto::HelloBody hb = hello_of(cb);
    CHECK(ha.reset_cause == static_cast<uint8_t>(proto::ResetCause::power_on));
    CHECK(hb.reset_cause == static_cast<uint8_t>(proto::ResetCause::brown_out));
    CHECK((ha.flags & proto::kHelloFlagCurrentSensorOk) != 0);
    CHECK((hb.flags & proto::kHelloFlagCurrentSensorOk) == 0);

    // A pose on board a moves only a's servos: every joint 10 deg from the default calibration's
    // zero (the standing pose), well inside its limits.
    proto::HoldPoseWire pose{};
    pose.mode = proto::kHoldServoAngles;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        pose.value[2 * leg] = -4634 + 1000;       // front motor
        pose.value[2 * leg + 1] = -13366 + 1000;  // rear motor
    }
    pose.value[8] = 1000;  // back
    proto::Frame cmd, reply;
    REQUIRE(proto::encode(pose, cmd, ca.next_seq()));
    REQUIRE(ca.command(cmd, &reply));
    CHECK(reply.type == proto::kAck);
    a.advance_us(300000);
    CHECK(a.firmware()->state() == proto::DeviceState::holding_pose);
    CHECK(b.firmware()->state() == proto::DeviceState::idle);
    CHECK(a.servos().commanded_us(0) != 0);
    CHECK(b.servos().commanded_us(0) == 0);
}

TEST_CASE("in-process: the supply voltage option reaches the firmware's telemetry") {
    emu::EmulatorOptions opt;
    opt.power.supply_v = 6.0f;
    opt.power.noise_ma = 0.0f;
    emu::EmulatedBoard board(opt);
    SteppedHost c = client_for(board);
    proto::Frame f;
    REQUIRE(c.wait_type(proto::kTelemetry, 200000, &f));
    proto::TelemetryWire t{};
    REQUIRE(proto::decode(f, t));
    // 6 V minus 0.15 ohm * ~0.12 A idle, in 4 mV steps.
    CHECK(uint16_t(t.bus_mv) == doctest::Approx(6000 - 18).epsilon(0.002));
    CHECK(int16_t(t.current_dma) == doctest::Approx(1200).epsilon(0.01));
}

TEST_CASE("in-process: a board without power is silent and deaf, and comes back with HELLO reset cause brown_out") {
    emu::EmulatedBoard board{emu::EmulatorOptions{}};
    SteppedHost c = client_for(board);
    hello_of(c);
    board.power_off();
    CHECK_FALSE(board.powered());
    CHECK(board.firmware() == nullptr);
    const uint64_t t0 = board.now_us();
    c.frames().clear();
    proto::Frame ping{};
    ping.type = proto::kPing;
    ping.seq = c.next_seq();
    c.send_frame(ping);
    board.advance_us(500000);
    CHECK(board.now_us() == t0 + 500000);                                       // the clock runs on
    CHECK_FALSE(c.wait_for([](const proto::Frame&) { return true; }, 100000));  // nothing answers
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) CHECK(board.servos().commanded_us(ch) == 0);
    board.reset(hal::ResetCause::brown_out);
    CHECK(board.powered());
    const proto::HelloBody h = hello_of(c);
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::brown_out));
}

TEST_CASE(
    "in-process: board-to-host corruption shows as CRC errors in the host's decoder, host-to-board faults as lost commands") {
    emu::EmulatorOptions opt;
    opt.uart.tx_faults = {0.0, 0.01, 3};
    emu::EmulatedBoard board(opt);
    SteppedHost c = client_for(board);
    board.advance_us(5000000);  // HELLO, then telemetry every 50 ms
    c.wait_for([](const proto::Frame&) { return false; }, 2000000);
    CHECK(board.uart().tx_faults().corrupted() > 5);
    CHECK(c.stats().crc_errors + c.stats().cobs_errors + c.stats().length_errors > 3);
    CHECK(c.frames().size() > 20);  // most frames still get through

    emu::EmulatorOptions quiet;
    quiet.uart.rx_faults = {1.0, 0.0, 3};  // every host byte lost
    emu::EmulatedBoard deaf(quiet);
    SteppedHost d = client_for(deaf);
    hello_of(d);
    proto::Frame ping{};
    ping.type = proto::kPing;
    ping.seq = d.next_seq();
    proto::Frame reply;
    CHECK_FALSE(d.command(ping, &reply));
    CHECK(deaf.uart().rx_faults().dropped() > 0);
}
