// spec §3 timing: phase and duty of each leg, and the back profile.
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "core/defaults.h"
#include "core/gait_scheduler.h"
#include "integer_reference.h"
#include "core/wire_convert.h"
#include <random>

using namespace gl;

namespace {

Gait uniform_gait(float period, float phi, float psi) {
    Gait g{};
    g.period_ms = period;
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = phi;
        g.duty[i] = psi;
    }
    g.stride_mm = 35.0f;
    return g;
}

void check_phase(const Gait& g, float t, bool stance, double progress, uint8_t leg = 0) {
    CAPTURE(t);
    const PhaseState s = leg_phase(g, leg, t);
    CHECK(s.stance == stance);
    CHECK(s.progress == doctest::Approx(progress).epsilon(1e-4).scale(1.0));
    CHECK(s.progress >= 0.0f);
    CHECK(s.progress < 1.0f);
}

}  // namespace

TEST_CASE("scheduler: T = 1000, phi = 0.25, psi = 0.6 worked by hand") {
    const Gait g = uniform_gait(1000.0f, 0.25f, 0.6f);
    check_phase(g, 0.0f, false, (0.75 - 0.6) / 0.4);  // p = 0.75
    check_phase(g, 250.0f, true, 0.0);                // touch-down
    check_phase(g, 550.0f, true, 0.5);
    check_phase(g, 849.0f, true, 0.599 / 0.6);  // last ms of stance
    check_phase(g, 850.0f, false, 0.0);         // lift-off
    check_phase(g, 1049.0f, false, 0.199 / 0.4);
    check_phase(g, 1249.0f, false, 0.399 / 0.4);  // last ms of swing
    check_phase(g, 1250.0f, true, 0.0);           // next touch-down
}

TEST_CASE("scheduler: each leg uses its own phase and duty") {
    Gait g = uniform_gait(800.0f, 0.0f, 0.5f);
    g.phase[2] = 0.5f;
    g.duty[3] = 0.25f;
    check_phase(g, 100.0f, true, 0.25, 0);
    check_phase(g, 100.0f, false, (0.625 - 0.5) / 0.5, 2);  // p = frac(0.125 - 0.5) = 0.625
    check_phase(g, 100.0f, true, 0.5, 3);
    check_phase(g, 300.0f, false, (0.375 - 0.25) / 0.75, 3);
}

TEST_CASE("scheduler: wrap-around when phi + psi > 1") {
    const Gait g = uniform_gait(1000.0f, 0.7f, 0.5f);
    check_phase(g, 0.0f, true, 0.6);      // p = frac(-0.7) = 0.3
    check_phase(g, 199.0f, true, 0.998);  // p = 0.499
    check_phase(g, 200.0f, false, 0.0);
    check_phase(g, 699.0f, false, 0.998);
    check_phase(g, 700.0f, true, 0.0);
    check_phase(g, 999.0f, true, 0.598);
}

TEST_CASE("scheduler: psi = 0 never stands, psi = 1 always stands, near 0 and 1 stay in range") {
    const Gait never = uniform_gait(500.0f, 0.1f, 0.0f);
    const Gait always = uniform_gait(500.0f, 0.1f, 1.0f);
    const Gait tiny = uniform_gait(500.0f, 0.1f, 1e-6f);
    const Gait huge = uniform_gait(500.0f, 0.1f, 1.0f - 1e-6f);
    int tiny_stance = 0, huge_swing = 0;
    for (float t = -1000.0f; t < 1000.0f; t += 0.25f) {
        const PhaseState a = leg_phase(never, 0, t);
        const PhaseState b = leg_phase(always, 0, t);
        CHECK_FALSE(a.stance);
        CHECK(b.stance);
        const double p = std::fmod(std::fmod(t / 500.0 - 0.1, 1.0) + 1.0, 1.0);
        CHECK(a.progress == doctest::Approx(p).epsilon(1e-4).scale(1.0));
        CHECK(b.progress == doctest::Approx(p).epsilon(1e-4).scale(1.0));
        for (const PhaseState& s : {a, b, leg_phase(tiny, 0, t), leg_phase(huge, 0, t)}) {
            CHECK(s.progress >= 0.0f);
            CHECK(s.progress < 1.0f);
        }
        tiny_stance += leg_phase(tiny, 0, t).stance;
        huge_swing += !leg_phase(huge, 0, t).stance;
    }
    // A 0.5 us stance (or swing) can only be hit at the sampled touch-down instants
    // t = 50 + 500k, of which four fall in the window; t = 50 and 550 are exact in float.
    CHECK(tiny_stance >= 2);
    CHECK(tiny_stance <= 4);
    CHECK(huge_swing <= 4);
}

TEST_CASE("scheduler: negative and large times") {
    const Gait g = uniform_gait(1000.0f, 0.25f, 0.6f);
    check_phase(g, -250.0f, true, 0.5 / 0.6);  // same as t = 750
    check_phase(g, -1000.0f, false, 0.375);    // same as t = 0
    check_phase(g, -150.0f, false, 0.0);       // same as t = 850 (lift-off)
    // Two hours into a run: t is still exact in float (< 2^24 ms) and so is the phase.
    check_phase(g, 7200000.0f + 250.0f, true, 0.0);
    check_phase(g, 7200000.0f + 849.0f, true, 0.599 / 0.6);
    check_phase(g, 7200000.0f + 850.0f, false, 0.0);
    // Very large t: no NaN, progress in range.
    const PhaseState s = leg_phase(g, 0, 3.0e9f);
    CHECK(s.progress >= 0.0f);
    CHECK(s.progress < 1.0f);
    // A non-integer period.
    const Gait h = uniform_gait(790.0f, 0.58f, 0.56f);
    check_phase(h, 790.0f * 1000.0f + 0.58f * 790.0f + 100.0f, true, 100.0 / (0.56 * 790.0));
}

TEST_CASE("back profile: A_b sin^2(pi s) while in its duty, flat otherwise") {
    FootPathConfig path = default_robot_config().path;  // A_b = 20 deg
    Gait g = uniform_gait(1000.0f, 0.0f, 0.5f);
    g.phase[kBackIndex] = 0.1f;
    g.duty[kBackIndex] = 0.4f;
    const double a = 20.0 * M_PI / 180.0;
    CHECK(back_bend_rad(g, path, 100.0f) == doctest::Approx(0.0).scale(1.0));  // start
    CHECK(back_bend_rad(g, path, 300.0f) == doctest::Approx(a));               // s = 0.5: peak
    CHECK(back_bend_rad(g, path, 200.0f) == doctest::Approx(a * 0.5));         // s = 0.25
    CHECK(back_bend_rad(g, path, 499.0f) == doctest::Approx(a * std::pow(std::sin(M_PI * 0.399 / 0.4), 2)));
    CHECK(back_bend_rad(g, path, 500.0f) == 0.0f);  // flat after its duty
    CHECK(back_bend_rad(g, path, 900.0f) == 0.0f);
    CHECK(back_bend_rad(g, path, 50.0f) == 0.0f);
    CHECK(back_bend_rad(g, path, -700.0f) == doctest::Approx(a));  // same as t = 300
    // Never negative, never above A_b.
    for (float t = 0; t < 2000; t += 1.0f) {
        const float b = back_bend_rad(g, path, t);
        CHECK(b >= 0.0f);
        CHECK(b <= a + 1e-6);
    }
    // psi_b = 0: the passive back is always flat.
    g.duty[kBackIndex] = 0.0f;
    for (float t = -500; t < 2000; t += 7.0f) CHECK(back_bend_rad(g, path, t) == 0.0f);
}

// ---- The control tick's integer paths against the float/double definitions ---------------

TEST_CASE("fraction_q16 is floor(r 65536 / d)") {
    std::mt19937 rng(1);
    std::uniform_int_distribution<uint32_t> dd(1, (1u << 31) - 1);
    for (int k = 0; k < 20000; ++k) {
        const uint32_t d = k < 100 ? static_cast<uint32_t>(k + 1) : dd(rng);
        const uint32_t r = std::uniform_int_distribution<uint32_t>(0, d - 1)(rng);
        CAPTURE(r);
        CAPTURE(d);
        CHECK(fraction_q16(r, d) == static_cast<uint16_t>((static_cast<uint64_t>(r) << 16) / d));
    }
    CHECK(fraction_q16(0, 5) == 0);
    CHECK(fraction_q16(4, 5) == 52428);
    CHECK(fraction_q16(65535, 65536) == 65535);
}

TEST_CASE("fraction16_q16 is fraction_q16 for every r < d <= 65536 tried") {
    std::mt19937 rng(5);
    std::uniform_int_distribution<uint32_t> dd(1, 65536);
    for (int k = 0; k < 200000; ++k) {
        // The edges (d = 1, 2, 65535, 65536; r = 0, d - 1, r with the top bit set), then random.
        const uint32_t edge_d[6] = {1, 2, 32769, 65535, 65536, 40000};
        const uint32_t d = k < 600 ? edge_d[k % 6] : dd(rng);
        const uint32_t r = k < 600 ? (k / 6 % 3 == 0   ? 0
                                      : k / 6 % 3 == 1 ? d - 1
                                                       : (d - 1) / 2 + (d - 1) % 2)
                                   : std::uniform_int_distribution<uint32_t>(0, d - 1)(rng);
        CAPTURE(r);
        CAPTURE(d);
        REQUIRE(fraction16_q16(static_cast<uint16_t>(r), d) == fraction_q16(r, d));
    }
}

TEST_CASE("cycle_q16: reference::frac(t/T) in Q16 and whole cycles, against double") {
    std::mt19937 rng(2);
    for (float T : {100.0f, 790.0f, 950.0f, 1234.0f, 5000.0f}) {
        Gait g = reference::paper_active();
        g.period_ms = T;
        GaitQ q;
        REQUIRE(prepare_gait_q(gait_to_wire(g), q));
        CHECK(q.period_us == static_cast<uint32_t>(T * 1000.0f));
        std::uniform_int_distribution<uint32_t> tt(0, 0xFFFFFFFFu);
        for (int k = 0; k < 5000; ++k) {
            // Also exact multiples of T and the microseconds around them.
            const int32_t off[3] = {0, 1, -1};
            const uint32_t t =
                k < 30 ? static_cast<uint32_t>(k / 3) * q.period_us + static_cast<uint32_t>(off[k % 3]) : tt(rng);
            uint16_t n = 0;
            const uint16_t c = cycle_q16(q, t, n);
            const double exact = static_cast<double>(t) / (T * 1000.0);
            const double want_n = std::floor(exact);
            CAPTURE(t);
            CHECK(n == static_cast<uint16_t>(std::min(want_n, 65535.0)));
            CHECK(c == static_cast<uint16_t>(std::floor(reference::frac(exact) * 65536.0)));
        }
    }
    // The wire carries whole milliseconds.
    Gait g = reference::paper_active();
    g.period_ms = 790.06f;
    GaitQ q;
    REQUIRE(prepare_gait_q(gait_to_wire(g), q));
    CHECK(q.period_us == 790000u);
}

TEST_CASE("prepare_gait_q refuses what the validator refuses, converts 1/10000 to Q16") {
    GaitQ q{};
    const proto::GaitWire good = gait_to_wire(reference::paper_active());
    proto::GaitWire g = good;
    g.period_ms = 99;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.period_ms = 5001;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.phase[2] = 10000;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.duty[4] = 10001;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.phase[0] = 9999;
    g.duty[1] = 10000;
    g.duty[2] = 1;
    REQUIRE(prepare_gait_q(g, q));
    CHECK(q.phase_q16[0] == 65529);  // round(0.9999 * 65536)
    CHECK(q.duty_q16[1] == 65536);
    CHECK(q.duty_q16[2] == 7);  // round(6.5536)
    CHECK(q.period_us == 790000u);
    for (uint32_t v = 0; v <= 10000; ++v)
        CHECK(ten_thousandths_to_q16(static_cast<uint16_t>(v)) == static_cast<uint32_t>(std::floor(v * 6.5536 + 0.5)));
}

TEST_CASE("leg_phase_q against the spec §3 definition in double") {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> cyc(0, 65535);
    for (float psi : {0.0f, 1e-4f, 0.15f, 0.3f, 0.56f, 0.95f, 0.9999f, 1.0f}) {
        for (float phi : {0.0f, 0.13f, 0.58f, 0.999f}) {
            Gait g = reference::paper_active();
            g.phase[1] = phi;
            g.duty[1] = psi;
            GaitQ q;
            REQUIRE(prepare_gait_q(gait_to_wire(g), q));  // these genes are exact in 1/10000
            for (int k = 0; k < 3000; ++k) {
                const uint16_t c = static_cast<uint16_t>(cyc(rng));
                const PhaseQ s = leg_phase_q(q, 1, c);
                const double p = reference::frac(c / 65536.0 - static_cast<double>(phi));
                const double margin = 1.5 / 65536.0;  // phi and psi rounded to 1/65536
                CAPTURE(psi);
                CAPTURE(phi);
                CAPTURE(c);
                if (std::fabs(p - psi) < margin || p < margin || p > 1.0 - margin) continue;  // boundary
                const bool stance = p < psi;
                REQUIRE(s.stance == stance);
                const double want = stance ? p / psi : (p - psi) / (1.0 - psi);
                const double span = stance ? psi : 1.0 - psi;
                CHECK(std::fabs(s.progress_q16 / 65536.0 - want) <= margin / span + 1.0 / 65536.0);
            }
        }
    }
}

TEST_CASE("sin2_pi_q16: within 2e-4 of sin^2(pi s) everywhere, exact ends") {
    double worst = 0.0;
    for (uint32_t u = 0; u <= 65535; ++u) {
        const double s = std::sin(reference::kPi * u / 65536.0);
        worst = std::max(worst, std::fabs(sin2_pi_q16(static_cast<uint16_t>(u)) / 65536.0 - s * s));
    }
    CHECK(worst < 2e-4);
    CHECK(sin2_pi_q16(0) == 0);
    CHECK(sin2_pi_q16(32768) == 65536);
    CHECK(sin2_pi_q16(16384) == 32768);
    for (uint32_t u = 1; u < 32768; u += 97)
        CHECK(sin2_pi_q16(static_cast<uint16_t>(u)) == sin2_pi_q16(static_cast<uint16_t>(65536 - u)));
}
