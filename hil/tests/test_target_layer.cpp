// HIL tests of the ATmega328P target layer alone, on the simulated board running the bring-up
// image (its text monitor is described in firmware/targets/atmega328p/bringup_main.cpp): servo
// pulse widths and frame timing from the pin edges, jitter under UART + I2C load, double
// buffering, the INA219 over interrupt-driven TWI, reset causes and EEPROM across a reset.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>

#include "hil_board.h"

using namespace gl::hil::test;
using namespace std::chrono_literals;

namespace {

bool skip_on_real_board() {
    if (real_board_port().empty()) return false;
    MESSAGE("skipped: GAITLAB_HIL_PORT is set and this test needs the simulated board's pin log");
    return true;
}

BoardConfig bringup(const std::string& ina = "present") {
    BoardConfig c;
    c.elf = GAITLAB_AVR_BRINGUP_ELF;
    c.ina219 = ina;
    return c;
}

void expect_ok(SerialLines& s, const std::string& cmd) {
    s.write_line(cmd);
    auto r = s.wait_for("OK", 2s);
    REQUIRE_MESSAGE(r.has_value(), "no OK for '" << cmd << "'");
}

struct Spread {
    double min = 1e9, max = -1e9;
    void add(double v) {
        min = std::min(min, v);
        max = std::max(max, v);
    }
    double width() const { return max - min; }
};

}  // namespace

TEST_CASE("servo pulses have the commanded widths within 1 us in an exact 20 ms frame") {
    if (skip_on_real_board()) return;
    SimulatedBoard board(bringup());
    SerialLines port(board.pty());
    REQUIRE(port.wait_for("HELLO", 3s));
    const uint16_t widths[9] = {500, 750, 1000, 1234, 1500, 1501, 1999, 2250, 2500};
    for (int ch = 0; ch < 9; ++ch) expect_ok(port, "P " + std::to_string(ch) + " " + std::to_string(widths[ch]));
    board.wait_sim_ms(600);
    board.quit();
    EdgeLog log = EdgeLog::load(board.edges_path());
    for (int ch = 0; ch < 9; ++ch) {
        CAPTURE(ch);
        const auto& p = log.pulses[ch];
        REQUIRE(p.size() >= 15);
        // The last 10 pulses are well after the command: all must match.
        for (size_t i = p.size() - 10; i < p.size(); ++i) {
            CHECK(std::fabs(p[i].width_us - widths[ch]) <= 1.0);
            if (i > 0) CHECK(std::fabs((p[i].rise_cycle - p[i - 1].rise_cycle) / 16.0 - 20000.0) <= 1.0);
        }
    }
    // The whole train fits in the first half of the frame (pulses start 3 ms after the frame
    // start, shifted by at most 40 x 24 us to keep distinct edges apart).
    // Compared within one frame a few before the end (the board stops at an arbitrary point, so
    // the last frame may hold only some of the channels' pulses).
    const int64_t ref = int64_t(log.pulses[0][log.pulses[0].size() - 5].rise_cycle);
    for (int ch = 1; ch < 9; ++ch) {
        CAPTURE(ch);
        int64_t d = INT64_MAX;
        for (const auto& p : log.pulses[ch])
            if (std::llabs(int64_t(p.rise_cycle) - ref) < std::llabs(d)) d = int64_t(p.rise_cycle) - ref;
        CHECK(std::llabs(d) <= 960 * 16);
    }
}

TEST_CASE("servo edges stay within 1 us under UART and I2C load") {
    if (skip_on_real_board()) return;
    SimulatedBoard board(bringup());
    SerialLines port(board.pty());
    REQUIRE(port.wait_for("HELLO", 3s));
    for (int ch = 0; ch < 9; ++ch) expect_ok(port, "P " + std::to_string(ch) + " " + std::to_string(1000 + 100 * ch));
    expect_ok(port, "L 1");  // the tick now reads three INA219 registers every 10 ms
    board.wait_sim_ms(100);
    const uint64_t load_from = board.stat("cycle");
    // Keep the UART busy both ways: each T line is answered with a ~20-byte line. The window is
    // 1.5 s of simulated time (a loaded machine runs the board slower than the wall clock).
    const uint64_t window_cycles = 24000000;  // 1.5 s at 16 MHz
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    int answers = 0;
    for (int round = 0; std::chrono::steady_clock::now() < give_up; ++round) {
        port.write_line("T");
        port.write_line("T");
        while (auto l = port.read_line(5ms)) answers += l->rfind("T ", 0) == 0;
        if (round % 8 == 7 && board.stat("cycle") - load_from >= window_cycles) break;
    }
    const uint64_t load_to = board.stat("cycle");
    const uint64_t i2c = board.stat("ina219_transactions");
    board.quit();
    CHECK(answers > 100);
    CHECK(i2c > 300);
    EdgeLog log = EdgeLog::load(board.edges_path());
    double worst_width = 0, worst_period = 0;
    for (int ch = 0; ch < 9; ++ch) {
        auto p = log.window(ch, load_from, load_to);
        REQUIRE(p.size() > 50);
        Spread w, period;
        for (size_t i = 0; i < p.size(); ++i) {
            w.add(p[i].width_us);
            if (i) period.add((p[i].rise_cycle - p[i - 1].rise_cycle) / 16.0);
        }
        worst_width = std::max(worst_width, w.width());
        worst_period = std::max(worst_period, period.width());
        CHECK(w.width() <= 1.0);
        CHECK(period.width() <= 1.0);
        CHECK(std::fabs(w.min - (1000 + 100 * ch)) <= 1.0);
    }
    MESSAGE("edge jitter under load: width spread " << worst_width << " us, period spread " << worst_period << " us");
}

TEST_CASE("a width update mid-frame never produces a runt or a stretched pulse") {
    if (skip_on_real_board()) return;
    SimulatedBoard board(bringup());
    SerialLines port(board.pty());
    REQUIRE(port.wait_for("HELLO", 3s));
    for (int i = 0; i < 60; ++i) {
        expect_ok(port, i % 2 ? "P 4 500" : "P 4 2500");
        board.wait_sim_ms(3 + (i * 7) % 17);  // hit every phase of the frame
    }
    board.quit();
    EdgeLog log = EdgeLog::load(board.edges_path());
    const auto& p = log.pulses[4];
    REQUIRE(p.size() > 20);
    int short_ones = 0, long_ones = 0;
    for (const Pulse& x : p) {
        bool is_short = std::fabs(x.width_us - 500) <= 1.0, is_long = std::fabs(x.width_us - 2500) <= 1.0;
        CHECK_MESSAGE((is_short || is_long), "pulse of " << x.width_us << " us");
        short_ones += is_short;
        long_ones += is_long;
    }
    CHECK(short_ones > 5);
    CHECK(long_ones > 5);
}

TEST_CASE(
    "the INA219 over interrupt-driven TWI: readings follow the servos and absent or NACKing sensors are reported without hanging") {
    if (skip_on_real_board()) return;
    SimulatedBoard board(bringup());
    SerialLines port(board.pty());
    REQUIRE(port.wait_for("HELLO", 3s));
    auto read_shunt = [&](int expect_status) {
        port.write_line("I");
        auto r = port.wait_for("I ", 2s);
        REQUIRE(r.has_value());
        int status = -1, shunt = 0, bus = 0, cur = 0;
        REQUIRE(std::sscanf(r->c_str(), "I %d %d %d %d", &status, &shunt, &bus, &cur) == 4);
        CHECK(status == expect_status);
        return shunt;
    };
    const int idle = read_shunt(0);                     // 10 uV per count over 0.1 ohm: 0.1 mA per count
    CHECK(idle == doctest::Approx(600).epsilon(0.05));  // board baseline 60 mA
    for (int ch = 0; ch < 9; ++ch) expect_ok(port, "P " + std::to_string(ch) + " 1500");
    // The model sees the new pulses from the next frame on; on a busy machine the simulation may
    // run slower than the wall clock, so wait for simulated time rather than sleep a fixed time.
    // The servos moving to the new pulse draw more for a moment: wait until two readings agree.
    int holding = idle, previous = -100000;
    for (int i = 0; i < 60 && (holding - idle < 9 * 120 * 0.95 || std::abs(holding - previous) > 10); ++i) {
        board.wait_sim_ms(50);
        previous = holding;
        holding = read_shunt(0);
    }
    CHECK(holding - idle == doctest::Approx(9 * 120).epsilon(0.05));  // 12 mA per held servo
    board.control("ina219 absent");
    read_shunt(1);  // hal::I2cStatus::nack_address
    board.control("ina219 nack");
    read_shunt(2);  // nack_data
    board.control("ina219 present");
    read_shunt(0);
}

TEST_CASE("reset causes power-on, external and watchdog with EEPROM kept across them") {
    if (skip_on_real_board()) return;
    SimulatedBoard board(bringup());
    SerialLines port(board.pty());
    auto hello = port.wait_for("HELLO", 3s);
    REQUIRE(hello.has_value());
    CHECK(hello->find("reset=power_on") != std::string::npos);
    expect_ok(port, "E 100 171");
    board.control("reset");
    hello = port.wait_for("HELLO", 3s);
    REQUIRE(hello.has_value());
    CHECK(hello->find("reset=external") != std::string::npos);
    port.write_line("R 100");
    auto r = port.wait_for("R ", 2s);
    REQUIRE(r.has_value());
    CHECK(*r == "R 100 171");
    port.write_line("H");  // stop ticking: the 500 ms watchdog must bite
    hello = port.wait_for("HELLO", 3s);
    REQUIRE(hello.has_value());
    CHECK(hello->find("reset=watchdog") != std::string::npos);
}
