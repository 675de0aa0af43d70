// EmulatedBoard in stepped time with a small test program in place of the firmware, so the
// board's own behaviour (scheduling, watchdog, reset, wiring of the HAL) is what is tested.
#include <doctest/doctest.h>

#include <atomic>
#include <string>
#include <thread>

#include "core/firmware.h"
#include "core/ina219.h"
#include "emulated_board.h"

using namespace gl::emu;

namespace {

struct ProbeState {
    int boots = 0;
    gl::hal::ResetCause last_cause = gl::hal::ResetCause::unknown;
    uint64_t polls = 0, ticks = 0;
    uint32_t first_tick_us = 0, last_tick_us = 0;
    bool kick = true;
    bool ina_ok = false;
    float last_ma = 0.0f;
};

// Echoes every received byte, announces each boot, sweeps servo 0 and samples the INA219.
class Probe final : public FirmwareInstance {
public:
    Probe(const gl::hal::Board& b, ProbeState& s) : b_(b), s_(s), ina_(b.i2c) {}
    void begin() override {
        ++s_.boots;
        s_.last_cause = b_.system.reset_cause();
        const std::string hello = "BOOT" + std::to_string(static_cast<int>(s_.last_cause));
        b_.uart.write(reinterpret_cast<const uint8_t*>(hello.data()), hello.size());
        s_.ina_ok = ina_.begin(0.1f, 3.2f);
    }
    void poll() override {
        ++s_.polls;
        uint8_t buf[64];
        const size_t n = b_.uart.read(buf, sizeof buf);
        if (n) b_.uart.write(buf, n);
    }
    void tick(bool) override {
        if (s_.ticks++ == 0) s_.first_tick_us = b_.clock.micros();
        s_.last_tick_us = b_.clock.micros();
        if (s_.kick) b_.system.watchdog_kick();
        b_.servos.set_pulse_us(0, (s_.ticks / 50) % 2 ? 2500 : 500);
        gl::Ina219::Sample smp{};
        if (s_.ina_ok && ina_.read(smp)) s_.last_ma = smp.current_ma;
    }

private:
    const gl::hal::Board& b_;
    ProbeState& s_;
    gl::Ina219 ina_;
};

FirmwareFactory probe(ProbeState& s) {
    return [&s](const gl::hal::Board& b) { return std::make_unique<Probe>(b, s); };
}

std::string text(const std::vector<uint8_t>& v) { return std::string(v.begin(), v.end()); }

}  // namespace

TEST_CASE("board: stepped time runs 100 ticks and 1000 polls per second") {
    ProbeState s;
    EmulatorOptions opt;
    EmulatedBoard board(opt, nullptr, probe(s));
    REQUIRE(board.host_link() != nullptr);
    board.advance_us(1000000);
    CHECK(board.now_us() == 1000000);
    CHECK(s.boots == 1);
    CHECK(s.last_cause == gl::hal::ResetCause::power_on);
    CHECK(s.ticks == 100);
    CHECK(s.first_tick_us == gl::kTickPeriodUs);
    CHECK(s.last_tick_us == 1000000);
    CHECK(s.polls == 1000);
    CHECK(text(board.host_link()->host_read()) == "BOOT1");
}

TEST_CASE("board: bytes in, echo out through the memory link") {
    ProbeState s;
    EmulatedBoard board(EmulatorOptions{}, nullptr, probe(s));
    board.advance_us(10000);
    board.host_link()->host_read();
    const std::string msg = "hello firmware";
    board.host_link()->host_write(std::vector<uint8_t>(msg.begin(), msg.end()));
    board.advance_us(5000);
    CHECK(text(board.host_link()->host_read()) == msg);
}

TEST_CASE("board: the INA219 sees idle current plus the moving servo") {
    ProbeState s;
    EmulatorOptions opt;
    opt.power.noise_ma = 0.0f;
    EmulatedBoard board(opt, nullptr, probe(s));
    board.advance_us(50000);
    REQUIRE(s.ina_ok);
    // Servo 0 slews from 90 deg to 0 at 600 deg/s for 150 ms: idle 120 + hold 8 + 250 mA.
    CHECK(board.servos().speed_deg_s(0) == doctest::Approx(-600.0));
    CHECK(s.last_ma == doctest::Approx(378.0).epsilon(0.01));
    board.advance_us(200000);
    CHECK(s.last_ma == doctest::Approx(128.0).epsilon(0.01));  // arrived: idle + hold
}

TEST_CASE("board: no INA219, or one that NACKs, is seen as such by the driver") {
    for (int variant = 0; variant < 2; ++variant) {
        ProbeState s;
        EmulatorOptions opt;
        (variant == 0 ? opt.ina219_present : opt.ina219_nack) = variant != 0;
        EmulatedBoard board(opt, nullptr, probe(s));
        board.advance_us(20000);
        CHECK_FALSE(s.ina_ok);
        CHECK(board.i2c().nacks() >= 1);
    }
}

TEST_CASE("board: watchdog resets a firmware that stops kicking") {
    ProbeState s;
    EmulatorOptions opt;
    opt.watchdog_timeout_us = 250000;
    opt.reset_cause = gl::hal::ResetCause::external;
    EmulatedBoard board(opt, nullptr, probe(s));
    board.advance_us(1000000);
    CHECK(board.resets() == 0);
    CHECK(s.last_cause == gl::hal::ResetCause::external);
    board.host_link()->host_read();

    s.kick = false;
    const uint64_t stopped_at = board.now_us();
    board.advance_us(240000);
    CHECK(board.resets() == 0);
    board.advance_us(10000);  // 250 ms since the last kick (the tick at stopped_at)
    CHECK(board.now_us() == stopped_at + 250000);
    CHECK(board.resets() == 1);
    CHECK(s.boots == 2);
    CHECK(s.last_cause == gl::hal::ResetCause::watchdog);
    CHECK(board.servos().commanded_us(0) == 0);  // the reset left every output off
    board.advance_us(5000);
    CHECK(text(board.host_link()->host_read()) == "BOOT4");
}

TEST_CASE("board: realtime clock runs against the wall clock") {
    ProbeState s;
    EmulatorOptions opt;
    opt.clock = ClockMode::realtime;
    EmulatedBoard board(opt, nullptr, probe(s));
    CHECK_THROWS_AS(board.advance_us(1000), std::logic_error);
    std::atomic<bool> stop{false};
    std::thread runner([&] { board.run_realtime(stop); });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
    runner.join();
    // Loose bounds: the machine may be busy, but ticks must follow time, not race ahead.
    CHECK(board.now_us() >= 300000);
    CHECK(s.ticks >= 10);
    CHECK(s.ticks <= board.now_us() / gl::kTickPeriodUs + 1);
}

TEST_CASE("board: bad options are refused with the option named") {
    EmulatorOptions opt;
    opt.poll_interval_us = 0;
    ProbeState s;
    CHECK_THROWS_WITH_AS(EmulatedBoard(opt, nullptr, probe(s)), doctest::Contains("poll_interval_us"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_reset_cause("cold"), doctest::Contains("'cold'"), std::invalid_argument);
    CHECK(parse_reset_cause("brown_out") == gl::hal::ResetCause::brown_out);
}
