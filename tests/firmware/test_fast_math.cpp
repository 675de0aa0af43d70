// core/fast_math: the fixed-point square root and atan2 the IK is built on, against libm in
// double precision over dense sweeps (all quadrants, both axes, short and full-range vectors).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>

#include "core/fast_math.h"

using namespace gl;

namespace {

constexpr double kQ20 = 1048576.0;

double angle_error(int32_t q20, double exact) { return std::fabs(std::remainder(q20 / kQ20 - exact, 2 * M_PI)); }

double sqrt_value(uint32_t a, uint32_t b) {
    int8_t e = 99;
    const uint16_t m = fm::sqrt_of_product(a, b, e);
    if (m != 0) {
        CHECK(m >= 0x8000u);  // a normalised mantissa
    }
    return std::ldexp(double(m), e);
}

}  // namespace

TEST_CASE("atan2_q20 within 7e-5 rad of atan2 over a dense sweep of directions and lengths") {
    double worst = 0.0, worst_at = 0.0;
    for (double len : {3.0, 40.0, 700.0, 12000.0, 32767.0}) {
        for (int i = 0; i < 100000; ++i) {
            const double t = -M_PI + 2 * M_PI * (i + 0.37) / 100000;
            const double xd = std::round(len * std::cos(t)), yd = std::round(len * std::sin(t));
            if (xd == 0 && yd == 0) continue;
            const int16_t x = static_cast<int16_t>(xd), y = static_cast<int16_t>(yd);
            const double e = angle_error(fm::atan2_q20(y, x), std::atan2(double(y), double(x)));
            if (e > worst) {
                worst = e;
                worst_at = t;
            }
        }
    }
    MESSAGE("worst atan2_q20 error " << worst << " rad at " << worst_at * 180 / M_PI << " deg");
    CHECK(worst < 7e-5);
}

TEST_CASE("atan2_q20 on the axes, the diagonals, the octant edges and the int16 extremes") {
    const int16_t big = std::numeric_limits<int16_t>::max();
    const int16_t most_negative = std::numeric_limits<int16_t>::min();
    struct Case {
        int16_t y, x;
    };
    const Case cases[] = {{0, 1},
                          {1, 0},
                          {0, -1},
                          {-1, 0},
                          {0, big},
                          {big, 0},
                          {0, most_negative},
                          {most_negative, 0},
                          {big, big},
                          {-big, big},
                          {big, -big},
                          {-big, -big},
                          {most_negative, most_negative},
                          {most_negative, big},
                          {1, 1},
                          {-1, -1},
                          {1, -1},
                          {7, 3},
                          {3, 7},
                          {-3, 7},
                          {12540, 30274},
                          {30274, 12540},
                          {1, big},
                          {-1, big},
                          {1, -big},
                          {-1, -big},
                          {big, 1},
                          {big, -1},
                          {big, big - 1},
                          {big - 1, big}};
    for (const Case& c : cases) {
        const double exact = std::atan2(double(c.y), double(c.x));
        CAPTURE(c.y);
        CAPTURE(c.x);
        CHECK(angle_error(fm::atan2_q20(c.y, c.x), exact) < 7e-5);
    }
    // The conventions of atan2: the +x axis is exactly 0, the -x axis +pi, the y axes +-pi/2.
    CHECK(fm::atan2_q20(0, 5) == 0);
    CHECK(fm::atan2_q20(0, -5) == fm::kPiQ20);
    CHECK(fm::atan2_q20(5, 0) == fm::kHalfPiQ20);
    CHECK(fm::atan2_q20(-5, 0) == -fm::kHalfPiQ20);
    CHECK(fm::atan2_q20(0, 0) == 0);
    CHECK(fm::kPiQ20 == std::lround(M_PI * kQ20));
    CHECK(fm::kTwoPiQ20 == std::lround(2 * M_PI * kQ20));
    // Results stay within [-pi, pi] and keep the quadrant.
    for (int i = 0; i < 4096; ++i) {
        const double t = -M_PI + 2 * M_PI * i / 4096;
        const int16_t y = static_cast<int16_t>(30000 * std::sin(t));
        const int16_t x = static_cast<int16_t>(30000 * std::cos(t));
        const int32_t a = fm::atan2_q20(y, x);
        CHECK(a >= -fm::kPiQ20);
        CHECK(a <= fm::kPiQ20);
        if (y > 0) CHECK(a > 0);
        if (y < 0) CHECK(a < 0);
    }
}

TEST_CASE("sqrt_of_product within 1e-4 relative over the uint32 range, as mantissa and exponent") {
    double worst = 0.0;
    for (int i = 1; i < 100000; ++i) {
        const uint32_t a = static_cast<uint32_t>(i) * 42943u + 17u;
        const uint32_t b = static_cast<uint32_t>(4000000000.0 / i) + 5u;
        worst = std::max(worst, std::fabs(sqrt_value(a, b) / std::sqrt(double(a) * b) - 1));
    }
    // Small operands (exact mantissas, shifted up) and neighbours of powers of two.
    for (uint32_t a = 1; a < 70000; a += 3) {
        worst = std::max(worst, std::fabs(sqrt_value(a, a + 3) / std::sqrt(double(a) * (a + 3)) - 1));
    }
    for (int k = 0; k < 32; ++k) {
        const uint32_t p = 1u << k;
        for (uint32_t q : {p, p - 1, p + 1, 4294967295u, 1u}) {
            if (q == 0) continue;
            worst = std::max(worst, std::fabs(sqrt_value(p, q) / std::sqrt(double(p) * q) - 1));
        }
    }
    MESSAGE("sqrt_of_product relative error " << worst);
    CHECK(worst < 1e-4);
    CHECK(sqrt_value(1, 1) == 1.0);
    CHECK(sqrt_value(4, 9) == doctest::Approx(6.0).epsilon(1e-4));
    int8_t e = 5;
    CHECK(fm::sqrt_of_product(0, 123, e) == 0);
    CHECK(e == 0);
    CHECK(fm::sqrt_of_product(123, 0, e) == 0);
    CHECK(sqrt_value(4294967295u, 4294967295u) == doctest::Approx(4294967295.0).epsilon(1e-4));
}

TEST_CASE("float_to_fixed rounds to nearest and fixed_to_float scales back exactly") {
    const uint32_t e8 = fm::float_exp_add(8);
    CHECK(fm::float_to_fixed(1.0f, e8) == 256);
    CHECK(fm::float_to_fixed(-1.0f, e8) == -256);
    CHECK(fm::float_to_fixed(0.0f, e8) == 0);
    CHECK(fm::float_to_fixed(-0.0f, e8) == 0);
    CHECK(fm::float_to_fixed(1e-40f, e8) == 0);  // subnormal
    CHECK(fm::float_to_fixed(17.5f, e8) == 4480);
    CHECK(fm::float_to_fixed(-80.0f, e8) == -20480);
    for (int i = -100000; i <= 100000; i += 7) {
        const float v = i * 0.0013f;
        CHECK(fm::float_to_fixed(v, e8) == static_cast<int32_t>(std::lround(double(v) * 256)));
    }
    CHECK(fm::fixed_to_float<20>(fm::kPiQ20) == doctest::Approx(M_PI).epsilon(1e-6));
    CHECK(fm::fixed_to_float<20>(-fm::kHalfPiQ20) == doctest::Approx(-M_PI / 2).epsilon(1e-6));
    CHECK(fm::fixed_to_float<16>(3) == 3.0f / 65536.0f);
    CHECK(fm::fixed_to_float<16>(0) == 0.0f);
}

TEST_CASE("mul_q30 is floor(a b / 2^30) for products below 2^62") {
    std::mt19937_64 rng(11);
    auto check = [](uint32_t a, uint32_t b) {
        const uint64_t p = static_cast<uint64_t>(a) * b;  // exact: both factors are below 2^32
        if (p >> 62) return;                              // outside the documented range
        CAPTURE(a);
        CAPTURE(b);
        REQUIRE(fm::mul_q30(a, b) == static_cast<uint32_t>(p >> 30));
    };
    // Carries out of the middle column: all-ones halves, and the powers of two around 2^16, 2^30.
    const uint32_t edges[] = {0u,          1u,          0xFFFFu,     0x10000u,    0x1FFFFu,   0x3FFFFFFFu,
                              0x40000000u, 0x7FFFFFFFu, 0xFFFF0000u, 0xFFFFFFFFu, 0x12345678u};
    for (uint32_t a : edges)
        for (uint32_t b : edges) check(a, b);
    for (int k = 0; k < 300000; ++k) {
        // Random magnitudes: a uniform 64-bit draw shifted down by a random 0..31 for each.
        const uint64_t r = rng();
        check(static_cast<uint32_t>(r) >> (r >> 59), static_cast<uint32_t>(r >> 32) >> ((r >> 54) & 31));
    }
}
