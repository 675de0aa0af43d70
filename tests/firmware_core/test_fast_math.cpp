// core/fast_math: the fixed-point square roots and atan2 the IK is built on, against libm in
// double precision over dense sweeps (all quadrants, both axes, tiny and huge vectors).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "core/fast_math.h"

using namespace gl;

namespace {

constexpr double kQ29 = 536870912.0;  // 2^29
constexpr double kQ30 = 1073741824.0;

double angle_error(int32_t q29, double exact) {
    return std::fabs(std::remainder(q29 / kQ29 - exact, 2 * M_PI));
}

}  // namespace

TEST_CASE("atan2_q29 within 3e-6 rad of atan2 over a dense sweep of directions and lengths") {
    double worst = 0.0, worst_at = 0.0;
    const double lengths[] = {3.0, 100.0, 30000.0, 1.0e6, 2.0e8, 2.1e9};
    for (double len : lengths) {
        for (int i = 0; i < 100000; ++i) {
            const double t = -M_PI + 2 * M_PI * (i + 0.37) / 100000;
            const double xd = std::round(len * std::cos(t)), yd = std::round(len * std::sin(t));
            if (xd == 0 && yd == 0) continue;
            const int32_t x = static_cast<int32_t>(xd), y = static_cast<int32_t>(yd);
            const double e = angle_error(fm::atan2_q29(y, x), std::atan2(double(y), double(x)));
            if (e > worst) { worst = e; worst_at = t; }
        }
    }
    MESSAGE("worst atan2_q29 error " << worst << " rad at " << worst_at * 180 / M_PI << " deg");
    CHECK(worst < 3e-6);
}

TEST_CASE("atan2_q29 on the axes, the diagonals, the octant edges and the int32 extremes") {
    const int32_t big = std::numeric_limits<int32_t>::max();
    const int32_t most_negative = std::numeric_limits<int32_t>::min();
    struct Case { int32_t y, x; };
    const Case cases[] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}, {0, big}, {big, 0}, {0, most_negative},
                          {most_negative, 0}, {big, big}, {-big, big}, {big, -big}, {-big, -big},
                          {most_negative, most_negative}, {1, 1}, {-1, -1}, {1, -1}, {7, 3},
                          {3, 7}, {-3, 7}, {12540, 30274}, {30274, 12540}, {1, big}, {-1, big},
                          {1, -big}, {-1, -big}, {big, 1}, {big, -1}};
    for (const Case& c : cases) {
        const double exact = std::atan2(double(c.y), double(c.x));
        CAPTURE(c.y);
        CAPTURE(c.x);
        CHECK(angle_error(fm::atan2_q29(c.y, c.x), exact) < 3e-6);
    }
    // The conventions of atan2: the +x axis is exactly 0, the -x axis +pi, the y axes +-pi/2.
    CHECK(fm::atan2_q29(0, 5) == 0);
    CHECK(fm::atan2_q29(0, -5) == fm::kPiQ29);
    CHECK(fm::atan2_q29(5, 0) == fm::kHalfPiQ29);
    CHECK(fm::atan2_q29(-5, 0) == -fm::kHalfPiQ29);
    CHECK(fm::atan2_q29(0, 0) == 0);
    // Results stay within [-pi, pi].
    for (int i = 0; i < 4096; ++i) {
        const double t = -M_PI + 2 * M_PI * i / 4096;
        const int32_t a = fm::atan2_q29(static_cast<int32_t>(1e9 * std::sin(t)),
                                        static_cast<int32_t>(1e9 * std::cos(t)));
        CHECK(a >= -fm::kPiQ29);
        CHECK(a <= fm::kPiQ29);
    }
}

TEST_CASE("angle_of_unit_q29 on exact unit vectors, within 2e-6 rad everywhere") {
    double worst = 0.0;
    for (int i = 0; i < 400000; ++i) {
        const double t = -M_PI + 2 * M_PI * i / 400000;
        const int32_t c = static_cast<int32_t>(std::lrint(std::cos(t) * kQ30));
        const int32_t s = static_cast<int32_t>(std::lrint(std::sin(t) * kQ30));
        worst = std::max(worst, angle_error(fm::angle_of_unit_q29(c, s), std::atan2(double(s), double(c))));
    }
    MESSAGE("worst angle_of_unit_q29 error " << worst << " rad");
    CHECK(worst < 2e-6);
}

TEST_CASE("unit_q30 gives unit length and keeps the direction") {
    double worst_len = 0.0, worst_dir = 0.0;
    for (int i = 0; i < 50000; ++i) {
        const double t = 2 * M_PI * i / 50000;
        const double len = std::pow(10.0, 1 + (i % 9));
        const int32_t x = static_cast<int32_t>(std::lrint(len * std::cos(t)));
        const int32_t y = static_cast<int32_t>(std::lrint(len * std::sin(t)));
        if (x == 0 && y == 0) continue;
        int32_t c, s;
        fm::unit_q30(x, y, c, s);
        worst_len = std::max(worst_len, std::fabs(std::hypot(double(c), double(s)) / kQ30 - 1));
        worst_dir = std::max(worst_dir, std::fabs(std::remainder(
            std::atan2(double(s), double(c)) - std::atan2(double(y), double(x)), 2 * M_PI)));
    }
    MESSAGE("unit_q30: length error " << worst_len << ", direction error " << worst_dir);
    CHECK(worst_len < 1e-7);
    CHECK(worst_dir < 1e-8);
}

TEST_CASE("rsqrt_q31 and sqrt_of_product") {
    double worst = 0.0;
    for (uint64_t x = 1ull << 30; x < (1ull << 32); x += 4099) {
        const double r = fm::rsqrt_q31(static_cast<uint32_t>(x)) / 2147483648.0;
        worst = std::max(worst, std::fabs(r * std::sqrt(x / kQ30) - 1));
    }
    CHECK(worst < 5e-8);
    double worst_p = 0.0;
    for (int i = 1; i < 20000; ++i) {
        const uint32_t a = static_cast<uint32_t>(i) * 104729u + 17u;
        const uint32_t b = static_cast<uint32_t>(4000000000.0 / i) + 5u;
        const double exact = std::sqrt(double(a) * b);
        // Relative 1e-7 or the final rounding to an integer.
        CHECK(std::fabs(fm::sqrt_of_product(a, b) - exact) <= std::max(1.0, 1e-7 * exact));
        worst_p = std::max(worst_p, std::fabs(fm::sqrt_of_product(a, b) / exact - 1));
    }
    MESSAGE("rsqrt_q31 relative error " << worst << ", sqrt_of_product " << worst_p);
    CHECK(fm::sqrt_of_product(0, 123) == 0);
    CHECK(fm::sqrt_of_product(4294967295u, 4294967295u) >= 4294967290u);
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
    CHECK(fm::fixed_to_float<29>(fm::kPiQ29) == doctest::Approx(M_PI).epsilon(1e-7));
    CHECK(fm::fixed_to_float<29>(-fm::kHalfPiQ29) == doctest::Approx(-M_PI / 2).epsilon(1e-7));
    CHECK(fm::fixed_to_float<29>(0) == 0.0f);
}
