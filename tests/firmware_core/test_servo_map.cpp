// Angle -> pulse mapping (hard limits always hold) and the slew limiter (never a step command).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstdlib>
#include <limits>
#include <random>

#include "core/defaults.h"
#include "core/servo_map.h"

using namespace gl;

TEST_CASE("angle_to_pulse_us on the default calibration") {
    ServoCalibration c = default_robot_config().servo[kBackServo];  // zero 0 rad
    CHECK(angle_to_pulse_us(c, 0.0f) == 1500);
    CHECK(angle_to_pulse_us(c, 0.1f) == 1564);                         // 63.66 us -> 1563.66
    CHECK(angle_to_pulse_us(c, static_cast<float>(M_PI / 2)) == 2400);  // 2500 clamped to max
    CHECK(angle_to_pulse_us(c, static_cast<float>(M_PI / 4)) == 2000);
    CHECK(angle_to_pulse_us(c, static_cast<float>(-M_PI / 4)) == 1000);
    CHECK(angle_to_pulse_us(c, -1.0f) == 863);                          // 1500 - 636.62 = 863.38
    c.direction = -1;
    CHECK(angle_to_pulse_us(c, 0.1f) == 1436);
    c.zero_angle_rad = 0.5f;
    CHECK(angle_to_pulse_us(c, 0.5f) == 1500);
    CHECK(angle_to_pulse_us(c, 0.6f) == 1436);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(angle_to_pulse_us(c, nan) == 1500);
    CHECK(angle_to_pulse_us(c, inf) == 600);   // direction -1: +inf -> the low limit
    CHECK(angle_to_pulse_us(c, -inf) == 2400);
    c.centre_us = 2450;                        // centre outside the limits: clamped too
    CHECK(angle_to_pulse_us(c, nan) == 2400);
}

TEST_CASE("the standing pose maps every leg servo to its centre pulse") {
    const RobotConfig cfg = default_robot_config();
    for (uint8_t i = 0; i < hal::kServoCount; ++i)
        CHECK(angle_to_pulse_us(cfg.servo[i], cfg.servo[i].zero_angle_rad) == 1500);
}

TEST_CASE("angle_to_pulse_us stays within the limits for 100000 random angles and calibrations") {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> angle(-20.0f, 20.0f);
    std::uniform_int_distribution<int> us(500, 2500);
    std::uniform_int_distribution<int> any_us(0, 65535);
    std::uniform_real_distribution<float> scale(-3000.0f, 3000.0f);
    const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(),
                              std::numeric_limits<float>::max(),
                              -std::numeric_limits<float>::max(), 1e30f, -1e30f, 0.0f};
    int failures = 0;
    for (int k = 0; k < 100000; ++k) {
        ServoCalibration c{};
        int a = us(rng), b = us(rng);
        if (a > b) std::swap(a, b);
        c.min_us = static_cast<uint16_t>(a);
        c.max_us = static_cast<uint16_t>(b);
        c.centre_us = static_cast<uint16_t>(k % 3 ? us(rng) : any_us(rng));
        c.direction = (k & 1) ? 1 : -1;
        c.us_per_rad = k % 17 == 0 ? specials[k % 8] : scale(rng);
        c.zero_angle_rad = k % 19 == 0 ? specials[(k / 19) % 8] : angle(rng);
        const float x = k % 7 == 0 ? specials[(k / 7) % 8] : angle(rng);
        const uint16_t p = angle_to_pulse_us(c, x);
        failures += (p < c.min_us || p > c.max_us);
    }
    CHECK(failures == 0);
}

TEST_CASE("slew step from deg/s: 600 deg/s at 100 Hz is 66.7 us per tick") {
    const ServoCalibration c = default_robot_config().servo[0];
    CHECK(slew_step_us(600.0f, c, 10000) == doctest::Approx(600.0 * M_PI / 180 * 2000 / M_PI * 0.01));
    CHECK(slew_step_us(600.0f, c, 10000) == doctest::Approx(66.667).epsilon(1e-4));
}

TEST_CASE("slew limiter never moves faster than the limit and always ends on the target") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> target(0, 3000);
    for (float step : {66.67f, 10.0f, 1.0f, 2.5f}) {
        CAPTURE(step);
        SlewLimiter s;
        s.set_limits(600, 2400);
        s.reset(1500);
        CHECK(s.current() == 1500);
        const int per_tick = std::max(1, int(std::floor(step)));
        for (int k = 0; k < 200; ++k) {
            const uint16_t goal = static_cast<uint16_t>(target(rng));
            const int want = std::clamp<int>(goal, 600, 2400);
            const int ticks = 3000;
            int prev = s.current();
            bool reached = false;
            for (int j = 0; j < ticks && !reached; ++j) {
                const int now = s.step(goal, step);
                CHECK(std::abs(now - prev) <= per_tick);
                CHECK(now >= 600);
                CHECK(now <= 2400);
                prev = now;
                reached = now == want;
            }
            CHECK(reached);
        }
    }
}

TEST_CASE("slow slew limits still progress at the average rate") {
    SlewLimiter s;
    s.reset(1000);
    for (int k = 0; k < 100; ++k) {
        const int before = s.current();
        const int after = s.step(2000, 0.3f);
        CHECK(after - before <= 1);
        CHECK(after >= before);
    }
    // 100 ticks at 0.3 us/tick: 30 us, the fractions carried over as credit.
    CHECK(s.current() >= 1029);
    CHECK(s.current() <= 1031);
    // A fractional limit above 1 us/tick: whole steps of floor(2.5) = 2 us, never 3.
    s.reset(1000);
    for (int k = 0; k < 100; ++k) {
        const int before = s.current();
        CHECK(s.step(2000, 2.5f) - before <= 2);
    }
    CHECK(s.current() >= 1200);
    CHECK(s.current() <= 1250);
}

TEST_CASE("slew limiter holds on NaN, zero or negative steps and clamps reset") {
    SlewLimiter s;
    s.set_limits(600, 2400);
    s.reset(3000);
    CHECK(s.current() == 2400);
    s.reset(100);
    CHECK(s.current() == 600);
    CHECK(s.step(2000, std::numeric_limits<float>::quiet_NaN()) == 600);
    CHECK(s.step(2000, 0.0f) == 600);
    CHECK(s.step(2000, -5.0f) == 600);
    CHECK(s.step(2000, std::numeric_limits<float>::infinity()) == 600);
    CHECK(s.step(2000, 1e9f) == 2000);  // a huge finite step is allowed to jump
    ServoCalibration c = default_robot_config().servo[0];
    c.min_us = 1000;
    c.max_us = 1200;
    s.set_limits(c);
    CHECK(s.current() == 1200);  // new limits pull the position in
    CHECK(s.step(2400, 50.0f) == 1200);
    CHECK(s.step(0, 50.0f) == 1150);
}
