#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "twin/pulse_map.h"
#include "twin_test_util.h"

TEST_CASE("pulse_to_angle_rad inverts the firmware's angle_to_pulse_us") {
    gl::RobotConfig cfg = gl::default_robot_config();
    cfg.servo[2].direction = -1;
    for (int ch : {0, 2, 8}) {
        for (float a : {-0.3f, 0.0f, 0.25f}) {
            const float angle = cfg.servo[ch].zero_angle_rad + a;
            const uint16_t us = gl::angle_to_pulse_us(cfg.servo[ch], angle);
            // Within the 1 us quantisation of the pulse.
            CHECK(std::fabs(gl::twin::pulse_to_angle_rad(cfg.servo[ch], us) - angle) < 1.0 / 636.0);
        }
    }
}

TEST_CASE("step keeps the physics clock in phase with the caller's clock") {
    gl::twin::Twin twin;
    twin.reset_pose(300, 200, 0, 0.0);
    for (int i = 0; i < 100; ++i) twin.step(0.0105);  // not a multiple of the 1 ms timestep
    CHECK(twin.time_s() == doctest::Approx(1.05).epsilon(1e-3));
    CHECK_THROWS_AS(twin.step(-1), std::invalid_argument);
    CHECK_THROWS_AS(twin.step(NAN), std::invalid_argument);
}

TEST_CASE("servo channels are checked, and pulses outside the servo's range are clamped") {
    gl::twin::Twin twin;
    CHECK_THROWS_WITH_AS(twin.set_servo_pulse(9, 1500), doctest::Contains("channel 9"), std::out_of_range);
    twin.set_servo_pulse(8, 3000);
    const auto& cal = twin.options().robot.servo[8];
    CHECK(twin.joint_targets_rad()[8] == doctest::Approx(gl::twin::pulse_to_angle_rad(cal, 2500)));
    CHECK(twin.servo_pulse(8) == 3000);
}

TEST_CASE("the supply sags with the current through source and shunt resistance") {
    gl::twin::Twin twin;
    uint16_t us[9];
    for (int ch = 0; ch < 9; ++ch) us[ch] = twin.options().robot.servo[ch].centre_us;
    twin.set_servo_pulses(us);
    twin.reset_pose(300, 200, 0);
    const auto& s = twin.options().supply;
    const double i_a = twin.servo_current_ma() / 1000.0;
    CHECK(twin.bus_voltage_v() == doctest::Approx(s.voltage_v - i_a * (s.source_resistance_ohm + s.shunt_ohm)));
    CHECK(twin.shunt_voltage_mv() == doctest::Approx(twin.servo_current_ma() * s.shunt_ohm));
    CHECK(twin.power_mw() == doctest::Approx(twin.bus_voltage_v() * twin.servo_current_ma()));
}

TEST_CASE("the same seed gives the same trial, and variation with another seed changes it") {
    const auto g = twin_test::paper_gait(true);
    gl::twin::TwinOptions o;
    o.variation = 0.1;
    o.seed = 7;
    gl::twin::Twin a(o), b(o);
    o.seed = 8;
    gl::twin::Twin c(o);
    const auto ra = twin_test::play_gait(a, g, 1);
    const auto rb = twin_test::play_gait(b, g, 1);
    const auto rc = twin_test::play_gait(c, g, 1);
    CHECK(ra.end.x_mm == rb.end.x_mm);
    CHECK(ra.energy_j == rb.energy_j);
    CHECK(ra.energy_j != rc.energy_j);
}
