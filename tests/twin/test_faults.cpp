// The twin's faults: the battery pack, a jammed servo, a push.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "twin/battery.h"
#include "twin_test_util.h"

namespace {

void stand(gl::twin::Twin& twin) {
    uint16_t us[9];
    for (int ch = 0; ch < 9; ++ch) us[ch] = twin.options().robot.servo[ch].centre_us;
    twin.set_servo_pulses(us);
    twin.reset_pose(300, 200, 0);
}

}  // namespace

TEST_CASE("NiMH cell curve: 1.38 V full, plateau, 1.00 V empty, falling past empty") {
    using gl::twin::BatteryPack;
    CHECK(BatteryPack::cell_ocv_v(1.0) == doctest::Approx(1.38));
    CHECK(BatteryPack::cell_ocv_v(0.5) == doctest::Approx(1.24));
    CHECK(BatteryPack::cell_ocv_v(0.15) == doctest::Approx(1.17));  // between 1.15 and 1.19
    CHECK(BatteryPack::cell_ocv_v(0.0) == doctest::Approx(1.00));
    CHECK(BatteryPack::cell_ocv_v(-0.05) == doctest::Approx(0.60));
    CHECK(BatteryPack::cell_ocv_v(-1.0) == 0.0);
    for (double s = -0.1; s < 1.0; s += 0.01) CHECK(BatteryPack::cell_ocv_v(s) <= BatteryPack::cell_ocv_v(s + 0.01));
}

TEST_CASE("a battery pack discharges by the charge drawn, sags by its resistance, and a swap refills it") {
    gl::twin::BatterySpec spec;
    spec.capacity_mah = 100;
    gl::twin::BatteryPack p(spec);
    CHECK(p.open_circuit_v() == doctest::Approx(4 * 1.38));
    CHECK(p.terminal_v(1000) == doctest::Approx(4 * 1.38 - 0.12));
    p.draw(500, 360);  // 50 mAh
    CHECK(p.used_mah() == doctest::Approx(50));
    CHECK(p.soc() == doctest::Approx(0.5));
    CHECK(p.open_circuit_v() == doctest::Approx(4 * 1.24));
    p.draw(500, 324);  // 45 mAh more: 5 % left, below the 20 % knee
    CHECK(p.soc() == doctest::Approx(0.05));
    CHECK(p.resistance_ohm() == doctest::Approx(0.12 * (1 + 1.5 * 0.75)));
    p.swap();
    CHECK(p.soc() == 1.0);
    CHECK(p.used_mah() == 0.0);
    spec.cells = 0;
    CHECK_THROWS_AS(gl::twin::BatteryPack{spec}, std::invalid_argument);
}

TEST_CASE("with a battery the twin's bus voltage falls as the pack empties, and swap_battery restores it") {
    gl::twin::TwinOptions o;
    o.timestep_s = 0.002;
    o.battery.capacity_mah = 2;  // a tiny pack: a few minutes of standing
    gl::twin::Twin twin(o);
    stand(twin);
    const auto& s = twin.options().supply;
    // The standing current through the pack's 0.12 ohm and the 0.25 ohm of tether and shunt.
    auto expected_bus = [&] {
        return 4 * gl::twin::BatteryPack::cell_ocv_v(twin.battery_soc()) -
               twin.servo_current_ma() * 1e-3 * (0.12 + s.source_resistance_ohm + s.shunt_ohm);
    };
    const double v_full = twin.bus_voltage_v();
    CHECK(twin.battery_soc() < 1.0);  // the settle drew from it
    CHECK(v_full == doctest::Approx(expected_bus()).epsilon(1e-3));
    double v_prev = v_full;
    int falls = 0, steps = 0;
    for (; steps < 200 && twin.battery_soc() > 0.05; ++steps) {
        twin.step(0.5);
        if (twin.bus_voltage_v() < v_prev) ++falls;
        v_prev = twin.bus_voltage_v();
    }
    CHECK(falls >= steps * 3 / 4);
    CHECK(twin.battery_soc() <= 0.05);
    CHECK(twin.battery_used_mah() == doctest::Approx(2 * (1 - twin.battery_soc())).epsilon(1e-6));
    CHECK(twin.bus_voltage_v() < 4.5);  // 4 x 1.10 V less the sag
    CHECK(twin.battery_voltage_v() > twin.bus_voltage_v());
    const double v_empty = twin.bus_voltage_v();
    twin.swap_battery();
    twin.step(0.01);
    CHECK(twin.battery_soc() > 0.99);
    CHECK(twin.bus_voltage_v() == doctest::Approx(expected_bus()).epsilon(1e-3));
    CHECK(twin.bus_voltage_v() > v_empty + 0.8);
}

TEST_CASE("without a battery the supply is the ideal source of PowerSupply") {
    gl::twin::Twin twin;
    stand(twin);
    twin.step(1.0);
    CHECK(twin.battery_soc() == 1.0);
    CHECK(twin.battery_voltage_v() == twin.options().supply.voltage_v);
}

TEST_CASE("a jammed servo holds its angle and draws stall current while its pulse asks for another") {
    gl::twin::TwinOptions o;
    o.timestep_s = 0.002;
    gl::twin::Twin twin(o);
    stand(twin);
    const int ch = 2;  // LF front motor
    const double q0 = twin.joint_angles_rad()[ch];
    const double idle = twin.servo_current_ma(ch);
    twin.jam_servo(ch, true);
    CHECK(twin.servo_jammed(ch));
    const auto& cal = twin.options().robot.servo[ch];
    twin.set_servo_pulse(ch, static_cast<uint16_t>(cal.centre_us + 150));  // ~13 deg away
    twin.step(0.5);
    CHECK(std::fabs(twin.joint_angles_rad()[ch] - q0) < 0.01);
    CHECK(twin.servo_current_ma(ch) == doctest::Approx(twin.options().leg_servo.stall_ma).epsilon(0.05));
    CHECK(twin.servo_current_ma(ch) > 3 * idle);  // holding the standing pose: ~100 mA
    // Freed, the servo follows its pulse again and the current falls back.
    twin.jam_servo(ch, false);
    twin.step(0.5);
    CHECK(std::fabs(twin.joint_angles_rad()[ch] - twin.joint_targets_rad()[ch]) < 0.05);
    CHECK(twin.servo_current_ma(ch) < 200);
    CHECK_THROWS_AS(twin.jam_servo(9, true), std::out_of_range);
}

TEST_CASE("a sideways push of 0.4 N s makes a standing robot fall, 0.1 N s does not") {
    for (double impulse : {0.1, 0.4}) {
        gl::twin::TwinOptions o;
        o.timestep_s = 0.002;
        o.walls.enabled = true;
        gl::twin::Twin twin(o);
        stand(twin);
        CHECK_FALSE(twin.fallen());
        twin.push(impulse, M_PI / 2);  // towards +y, the robot's left
        twin.step(2.0);
        CAPTURE(impulse);
        CHECK(twin.fallen() == (impulse > 0.2));
    }
    gl::twin::Twin twin;
    CHECK_THROWS_AS(twin.push(-1, 0), std::invalid_argument);
}
