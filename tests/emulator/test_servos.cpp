// The MG90S shaft model: lag behind the command at the servo's slew rate.
#include <doctest/doctest.h>

#include <vector>

#include "sim_ina219.h"
#include "sim_servos.h"

using gl::emu::ServoState;
using gl::emu::SimServos;

namespace {
void run(SimServos& s, uint64_t& t, uint64_t until, uint64_t dt = 1000) {
    while (t < until) {
        t += dt;
        s.advance(t);
    }
}
}  // namespace

TEST_CASE("servo model: pulse to angle") {
    SimServos s;
    CHECK(s.pulse_to_deg(500) == doctest::Approx(0.0));
    CHECK(s.pulse_to_deg(1500) == doctest::Approx(90.0));
    CHECK(s.pulse_to_deg(2500) == doctest::Approx(180.0));
    CHECK(s.pulse_to_deg(3000) == doctest::Approx(180.0));  // beyond the stop: clamped
    CHECK(s.pulse_to_deg(100) == doctest::Approx(0.0));
}

TEST_CASE("servo model: a 60 degree move takes 0.1 s") {
    SimServos s;
    uint64_t t = 0;
    s.advance(t);
    s.set_pulse_us(3, 1500);
    run(s, t, 20000);
    CHECK(s.angle_deg(3) == doctest::Approx(90.0));
    s.set_pulse_us(3, 2167);  // 150.03 deg
    CHECK(s.commanded_us(3) == 2167);
    run(s, t, 70000);  // 50 ms later: halfway
    CHECK(s.angle_deg(3) == doctest::Approx(120.0).epsilon(0.001));
    CHECK(s.speed_deg_s(3) == doctest::Approx(600.0));
    run(s, t, 119000);  // 99 ms: not there yet
    CHECK(s.angle_deg(3) < 150.0f);
    run(s, t, 125000);  // just after 0.1 s: arrived and stopped
    CHECK(s.angle_deg(3) == doctest::Approx(150.03).epsilon(0.0005));
    CHECK(s.speed_deg_s(3) == doctest::Approx(0.0));
    // Other channels never moved.
    CHECK(s.angle_deg(0) == doctest::Approx(90.0));
    CHECK_FALSE(s.state(0).powered());
}

TEST_CASE("servo model: limp and blocked shafts, bad channel") {
    SimServos s;
    uint64_t t = 0;
    s.advance(t);
    s.set_pulse_us(0, 500);
    run(s, t, 50000);  // 30 deg of travel toward 0
    CHECK(s.angle_deg(0) == doctest::Approx(60.0).epsilon(0.001));
    s.set_pulse_us(0, 0);  // limp: stays where it is
    run(s, t, 200000);
    CHECK(s.angle_deg(0) == doctest::Approx(60.0).epsilon(0.001));
    CHECK(s.speed_deg_s(0) == 0.0f);

    s.set_blocked(1, true);
    s.set_pulse_us(1, 2500);
    run(s, t, 300000);
    CHECK(s.angle_deg(1) == doctest::Approx(90.0));
    CHECK(s.state(1).stalled());

    s.set_pulse_us(9, 1500);
    CHECK(s.bad_channel_commands() == 1);
}

TEST_CASE("servo model: history shows the lag behind each command") {
    SimServos s;
    std::vector<std::pair<uint64_t, float>> hist;
    std::vector<uint16_t> commands;
    s.on_history([&](uint64_t t, const std::array<ServoState, SimServos::kChannels>& st) {
        hist.emplace_back(t, st[8].angle_deg);
    });
    s.on_command([&](uint64_t, uint8_t ch, uint16_t w) {
        if (ch == 8) commands.push_back(w);
    });
    uint64_t t = 0;
    s.advance(t);
    s.set_pulse_us(8, 1000);  // 45 deg: 45 deg of travel = 75 ms
    run(s, t, 100000, 5000);
    REQUIRE(hist.size() == 20);
    CHECK(commands == std::vector<uint16_t>{1000});
    CHECK(hist[0].second == doctest::Approx(87.0));   // 600 deg/s * 5 ms
    CHECK(hist[13].second == doctest::Approx(48.0));  // 70 ms
    CHECK(hist[14].second == doctest::Approx(45.0));  // 75 ms: arrived
    CHECK(hist[19].second == doctest::Approx(45.0));
}

TEST_CASE("power model: moving and stalled servos draw current, the supply sags") {
    gl::emu::Ina219Model chip(0.1f);
    SimServos s;
    gl::emu::PowerModelParams p;
    p.noise_ma = 0.0f;
    gl::emu::SimIna219 power(chip, s, p);
    uint64_t t = 0;
    s.advance(t);
    power.update(t);
    CHECK(power.last_current_ma() == doctest::Approx(120.0));  // idle, all limp
    CHECK(power.last_bus_v() == doctest::Approx(5.0 - 0.120 * 0.15));

    for (uint8_t ch = 0; ch < 8; ++ch) s.set_pulse_us(ch, 2500);  // 90 deg of travel each
    run(s, t, 10000);
    power.update(t);
    CHECK(power.last_current_ma() == doctest::Approx(120.0 + 8 * (8.0 + 250.0)));
    run(s, t, 300000);  // arrived: holding only
    power.update(t);
    CHECK(power.last_current_ma() == doctest::Approx(120.0 + 8 * 8.0));

    s.set_blocked(0, true);
    s.set_pulse_us(0, 500);
    run(s, t, 310000);
    power.update(t);
    CHECK(power.last_current_ma() == doctest::Approx(120.0 + 8 * 8.0 + 650.0));

    power.set_current_source([](uint64_t) { return 777.0f; });
    power.update(t);
    CHECK(power.last_current_ma() == doctest::Approx(777.0));
}
