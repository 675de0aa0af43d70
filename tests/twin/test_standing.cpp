#include <doctest/doctest.h>

#include <cmath>

#include "twin_test_util.h"

namespace {

void centre_pulses(gl::twin::Twin& twin) {
    uint16_t us[9];
    for (int ch = 0; ch < 9; ++ch) us[ch] = twin.options().robot.servo[ch].centre_us;  // standing pose
    twin.set_servo_pulses(us);
}

}  // namespace

TEST_CASE("a standing robot stays put: LED drift < 2 mm over 5 s") {
    gl::twin::Twin twin;
    centre_pulses(twin);
    twin.reset_pose(300, 200, 0.3);
    const auto a = twin.led_pose();
    // Started where asked: LED over the back hinge, at the requested heading.
    CHECK(a.x_mm == doctest::Approx(300).epsilon(0.01));
    CHECK(a.y_mm == doctest::Approx(200).epsilon(0.01));
    CHECK(a.heading_rad == doctest::Approx(0.3).epsilon(0.02));
    double path = 0;
    auto prev = a;
    for (int i = 0; i < 500; ++i) {
        twin.step(0.01);
        const auto p = twin.led_pose();
        path += std::hypot(p.x_mm - prev.x_mm, p.y_mm - prev.y_mm);
        prev = p;
    }
    const auto b = twin.led_pose();
    CHECK(std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm) < 2.0);
    CHECK(std::fabs(b.heading_rad - a.heading_rad) < 0.01);
    CHECK(path < 2.0);  // Lpath near 0
    CHECK_FALSE(twin.fallen());
    // Holding the body up costs torque: more than nine idle servos, far below nine stalls.
    CHECK(twin.servo_current_ma() > 9 * twin.options().leg_servo.idle_ma + 50);
    CHECK(twin.servo_current_ma() < 2000);
}

TEST_CASE("a limp robot sinks: the servos are what holds it up") {
    gl::twin::Twin held, limp;
    centre_pulses(held);
    held.reset_pose(300, 200, 0);
    limp.reset_pose(300, 200, 0);  // never given pulses: every servo limp
    limp.step(1.0);
    held.step(1.0);
    CHECK(limp.led_pose().z_mm < held.led_pose().z_mm - 15.0);
    CHECK(limp.servo_current_ma() ==
          doctest::Approx(8 * limp.options().leg_servo.idle_ma + limp.options().back_servo.idle_ma));
}

TEST_CASE("a payload makes standing cost more current") {
    gl::twin::TwinOptions o;
    gl::twin::Twin light(o);
    o.payload_g = 100;
    gl::twin::Twin heavy(o);
    for (auto* t : {&light, &heavy}) {
        centre_pulses(*t);
        t->reset_pose(300, 200, 0, 1.0);
        t->step(1.0);
    }
    CHECK(heavy.servo_current_ma() > light.servo_current_ma() + 50);
    CHECK(heavy.bus_voltage_v() < light.bus_voltage_v());
}
