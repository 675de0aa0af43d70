#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "twin/servo_model.h"

using gl::twin::servo_drive;
using gl::twin::ServoSpec;

TEST_CASE("MG90S spec carries the data-sheet numbers") {
    const ServoSpec s = ServoSpec::mg90s();
    CHECK(s.stall_torque_nm == doctest::Approx(0.1765).epsilon(0.001));      // 1.8 kgf*cm
    CHECK(s.no_load_speed_rad_s == doctest::Approx(10.472).epsilon(0.001));  // 60 deg / 0.1 s
    CHECK(s.deadband_us == 5.0);
    CHECK(s.mass_g == 13.4);
}

TEST_CASE("inside the dead band the servo applies nothing and draws idle current") {
    const ServoSpec s = ServoSpec::mg90s();
    const double half = 0.004;
    auto d = servo_drive(s, 0.0035, 0.0, 0.2, half, false);
    CHECK(d.torque_nm == 0.0);
    CHECK(d.current_ma == doctest::Approx(s.idle_ma));
    // Just outside it drives, proportionally to the error beyond the band.
    auto e = servo_drive(s, 0.014, 0.0, 0.0, half, false);
    CHECK(e.torque_nm == doctest::Approx(s.kp_nm_per_rad * 0.010));
    auto f = servo_drive(s, -0.014, 0.0, 0.0, half, false);
    CHECK(f.torque_nm == doctest::Approx(-s.kp_nm_per_rad * 0.010));
}

TEST_CASE("torque saturates at stall and the current then is the stall current") {
    const ServoSpec s = ServoSpec::mg90s();
    auto d = servo_drive(s, 1.0, 0.0, 0.0, 0.0, false);
    CHECK(d.torque_nm == doctest::Approx(s.stall_torque_nm));
    CHECK(d.current_ma == doctest::Approx(s.stall_ma));
}

TEST_CASE("the motor cannot drive beyond its no-load speed but can always brake") {
    const ServoSpec s = ServoSpec::mg90s();
    // Half the no-load speed, big error ahead: half the stall torque is left.
    auto half = servo_drive(s, 1.0, 0.0, 0.5 * s.no_load_speed_rad_s, 0.0, false);
    CHECK(half.torque_nm == doctest::Approx(0.5 * s.stall_torque_nm));
    // At no-load speed: no drive torque, running current = the no-load current.
    auto top = servo_drive(s, 1.0, 0.0, s.no_load_speed_rad_s, 0.0, false);
    CHECK(top.torque_nm == doctest::Approx(0.0));
    CHECK(top.current_ma == doctest::Approx(s.no_load_ma));
    // Moving the wrong way fast: full braking torque towards the target.
    auto brake = servo_drive(s, 1.0, 0.0, -s.no_load_speed_rad_s, 0.0, false);
    CHECK(brake.torque_nm == doctest::Approx(s.stall_torque_nm));
}

TEST_CASE("current grows with torque") {
    const ServoSpec s = ServoSpec::mg90s();
    double last = 0;
    for (double err : {0.005, 0.01, 0.02, 0.04}) {
        auto d = servo_drive(s, err, 0.0, 0.0, 0.0, false);
        CHECK(d.current_ma > last);
        last = d.current_ma;
    }
}

TEST_CASE("a limp servo (no pulses) applies no torque whatever the error") {
    const ServoSpec s = ServoSpec::vex393_5v();
    auto d = servo_drive(s, 1.0, 0.0, 3.0, 0.0, true);
    CHECK(d.torque_nm == 0.0);
    CHECK(d.current_ma == doctest::Approx(s.idle_ma));
}
