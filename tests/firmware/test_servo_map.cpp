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
#include "integer_reference.h"
#include "core/wire_convert.h"

using namespace gl;

TEST_CASE("angle_to_pulse_us on the default calibration") {
    ServoCalibration c = default_robot_config().servo[kBackServo];  // zero 0 rad
    CHECK(angle_to_pulse_us(c, 0.0f) == 1500);
    CHECK(angle_to_pulse_us(c, 0.1f) == 1564);                          // 63.66 us -> 1563.66
    CHECK(angle_to_pulse_us(c, static_cast<float>(M_PI / 2)) == 2400);  // 2500 clamped to max
    CHECK(angle_to_pulse_us(c, static_cast<float>(M_PI / 4)) == 2000);
    CHECK(angle_to_pulse_us(c, static_cast<float>(-M_PI / 4)) == 1000);
    CHECK(angle_to_pulse_us(c, -1.0f) == 863);  // 1500 - 636.62 = 863.38
    c.direction = -1;
    CHECK(angle_to_pulse_us(c, 0.1f) == 1436);
    c.zero_angle_rad = 0.5f;
    CHECK(angle_to_pulse_us(c, 0.5f) == 1500);
    CHECK(angle_to_pulse_us(c, 0.6f) == 1436);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(angle_to_pulse_us(c, nan) == 1500);
    CHECK(angle_to_pulse_us(c, inf) == 600);  // direction -1: +inf -> the low limit
    CHECK(angle_to_pulse_us(c, -inf) == 2400);
    c.centre_us = 2450;  // centre outside the limits: clamped too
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
                              -std::numeric_limits<float>::max(),
                              1e30f,
                              -1e30f,
                              0.0f};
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

// ---- The control tick's integer paths against the float/double definitions ---------------

TEST_CASE("angle_rad_to_q16 rounds to nearest, saturates, flags NaN") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> a(-7.0f, 7.0f);
    for (int k = 0; k < 20000; ++k) {
        const float v = a(rng);
        const double want = std::round(static_cast<double>(v) * 65536.0);
        CAPTURE(v);
        CHECK(std::fabs(angle_rad_to_q16(v) - want) <= 0.0);
    }
    CHECK(angle_rad_to_q16(0.0f) == 0);
    CHECK(angle_rad_to_q16(1e-30f) == 0);
    CHECK(angle_rad_to_q16(1e6f) == (1 << 29));
    CHECK(angle_rad_to_q16(-1e6f) == -(1 << 29));
    CHECK(angle_rad_to_q16(std::numeric_limits<float>::infinity()) == (1 << 29));
    CHECK(angle_rad_to_q16(-std::numeric_limits<float>::infinity()) == -(1 << 29));
    CHECK(angle_rad_to_q16(std::numeric_limits<float>::quiet_NaN()) == kAngleNanQ16);
}

TEST_CASE("cdeg_to_q16 rounds 0.01 deg to Q16 rad") {
    for (int32_t v = -32768; v <= 32768; ++v) {
        const double exact = v * reference::kPi / 18000.0 * 65536.0;
        CAPTURE(v);
        CHECK(std::fabs(cdeg_to_q16(v) - exact) <= 0.5 + 1e-6 * std::fabs(exact));
    }
    CHECK(cdeg_to_q16(18000) == 205887);  // round(pi 65536)
    CHECK(cdeg_to_q16(-18000) == -205887);
}

TEST_CASE("angle_q16_to_pulse_us equals angle_to_pulse_us except near a rounding tie") {
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> angle(-6.5f, 6.5f);
    std::uniform_int_distribution<int> scale(1, 65535), zero(-32768, 32767), centre(500, 2500);
    const FirmwareConfig def = to_firmware_config(default_robot_config());
    int compared = 0;
    for (int k = 0; k < 40000; ++k) {
        proto::ServoCalWire w = def.servo[k % 9];
        if (k % 2) {  // a random calibration as SET_SERVO_CAL can make it
            w.scale_dus_per_rad = static_cast<uint16_t>(scale(rng));
            w.zero_cdeg = static_cast<int16_t>(zero(rng));
            w.direction = (k / 2) % 2 ? 1 : -1;
            w.min_us = static_cast<uint16_t>(std::min(centre(rng), 2400));
            w.max_us = static_cast<uint16_t>(std::max<int>(w.min_us + 1, centre(rng)));
            w.centre_us = static_cast<uint16_t>((w.min_us + w.max_us) / 2);
        }
        const ServoCalibration c = servo_cal_from_wire(w);  // what the host means by the record
        // Angles on the Q16 grid, so both functions see the same value.
        const int32_t q = angle_rad_to_q16(angle(rng));
        const float a = static_cast<float>(q / 65536.0);
        const ServoMapQ m = prepare_servo_map(w);
        const uint16_t got = angle_q16_to_pulse_us(w, m, q);
        const uint16_t want = angle_to_pulse_us(c, a);
        const double exact =
            c.centre_us + c.direction * static_cast<double>(c.us_per_rad) * (a - static_cast<double>(c.zero_angle_rad));
        // The stated bound: zero and scale rounded to Q16, plus the float's own rounding.
        const double tie =
            c.us_per_rad / 131072.0 + std::fabs(a - static_cast<double>(c.zero_angle_rad)) / 131072.0 + 1e-3;
        CAPTURE(exact);
        CAPTURE(tie);
        CHECK(got >= uint16_t(w.min_us));
        CHECK(got <= uint16_t(w.max_us));
        if (std::fabs(reference::frac(exact) - 0.5) < tie) {
            CHECK(std::abs(int(got) - int(want)) <= 1);
        } else {
            CHECK(got == want);
            ++compared;
        }
    }
    CHECK(compared > 38000);
    proto::ServoCalWire w = def.servo[0];
    const ServoMapQ m = prepare_servo_map(w);
    CHECK(angle_q16_to_pulse_us(w, m, kAngleNanQ16) == uint16_t(w.centre_us));
    CHECK(angle_q16_to_pulse_us(w, m, 1 << 29) == uint16_t(w.direction > 0 ? w.max_us : w.min_us));
    CHECK(angle_q16_to_pulse_us(w, m, -(1 << 29)) == uint16_t(w.direction > 0 ? w.min_us : w.max_us));
    // A zero scale holds the centre; min > max never exceeds max.
    w.scale_dus_per_rad = 0;
    CHECK(angle_q16_to_pulse_us(w, prepare_servo_map(w), 12345) == uint16_t(w.centre_us));
    w = def.servo[0];
    w.min_us = 2000;
    w.max_us = 1000;
    CHECK(angle_q16_to_pulse_us(w, prepare_servo_map(w), 0) <= 1000);
}

TEST_CASE("slew_step_q8 from the wire's deg/s and 0.1 us/rad: floor of the 20 ms servo frame's limit in 1/256 us") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> speed(0, 65535), scale(0, 65535);
    for (int k = 0; k < 100000; ++k) {
        const uint16_t v = static_cast<uint16_t>(k < 3000 ? k : speed(rng));
        const uint16_t s = static_cast<uint16_t>(k < 3000 ? 6366 : scale(rng));
        const double exact = v * reference::kPi / 180.0 * (s / 10.0) * (kServoFramePeriodUs * 1e-6) * 256.0;
        const uint32_t got = slew_step_q8(v, s);
        CAPTURE(v);
        CAPTURE(s);
        if (v == 0 || s == 0) {
            CHECK(got == 0);
        } else {
            // floor, give or take the constant's and the product's last bits
            CHECK(std::fabs(got - std::max(1.0, std::floor(exact))) <= 1.0 + exact * 2e-7);
        }
    }
    CHECK(slew_step_q8(600, 6366) == 34132);  // MG90S default: 133.3 us per frame
    CHECK(slew_step_q8(1, 1) == 1);           // 0.0045 / 256 us: at least one
}

TEST_CASE("slew_step_q8: floor of the limit in 1/256 us, at least 1, saturated, 0 = hold") {
    CHECK(slew_step_q8(66.67f) == static_cast<uint32_t>(66.67f * 256.0f));
    CHECK(slew_step_q8(0.3f) == 76);
    CHECK(slew_step_q8(1e-9f) == 1);
    CHECK(slew_step_q8(0.0f) == 0);
    CHECK(slew_step_q8(-1.0f) == 0);
    CHECK(slew_step_q8(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(slew_step_q8(std::numeric_limits<float>::infinity()) == 0);
    CHECK(slew_step_q8(1e9f) == 65535u * 256u);
    // The default MG90S limit: 600 deg/s at 636.6 us/rad, 10 ms ticks.
    const RobotConfig cfg = default_robot_config();
    const float per_tick = slew_step_us(cfg.max_slew_deg_per_s, cfg.servo[0], 10000);
    CHECK(std::fabs(slew_step_q8(per_tick) / 256.0 - per_tick) < 1.0 / 256.0);
    // step_q8 with that limit moves like step() with the float limit.
    SlewLimiter a, b;
    a.reset(1000);
    b.reset(1000);
    for (int k = 0; k < 50; ++k) CHECK(a.step(2400, per_tick) == b.step_q8(2400, slew_step_q8(per_tick)));
}
