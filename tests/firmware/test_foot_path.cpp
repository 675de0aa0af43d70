// The foot path: stance line, swing arc, continuity at both switches, mirror for walking backward.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "core/defaults.h"
#include "core/foot_path.h"
#include "core/gait_scheduler.h"
#include "integer_reference.h"
#include "core/wire_convert.h"
#include <random>

using namespace gl;

namespace {

FootPathConfig path_cfg() {
    FootPathConfig p = default_robot_config().path;
    p.x_offset_mm = 4.0f;  // off-centre, so the mirror is a real test
    return p;
}

Gait leg0_gait(float psi, float stride) {
    Gait g{};
    g.period_ms = 1000.0f;
    g.phase[0] = 0.0f;
    g.duty[0] = psi;
    g.stride_mm = stride;
    return g;
}

// Foot of leg 0 at time t (double for finite differences).
FootTarget at(const Gait& g, const FootPathConfig& p, double t, int8_t dir = 1) {
    return foot_target(p, g.stride_mm, g.duty[0], leg_phase(g, 0, static_cast<float>(t)), dir);
}

}  // namespace

TEST_CASE("stance: straight line of exactly L at constant speed, front to back") {
    const FootPathConfig p = path_cfg();
    const float L = 40.0f;
    const FootTarget start = foot_target(p, L, 0.6f, PhaseState{true, 0.0f}, 1);
    const FootTarget end = foot_target(p, L, 0.6f, PhaseState{true, 1.0f}, 1);
    CHECK(start.x_mm == doctest::Approx(4.0 + 20.0));
    CHECK(end.x_mm == doctest::Approx(4.0 - 20.0));
    CHECK(start.x_mm - end.x_mm == doctest::Approx(L).epsilon(1e-6));
    double prev = start.x_mm;
    for (int k = 1; k <= 100; ++k) {
        const FootTarget f = foot_target(p, L, 0.6f, PhaseState{true, k / 100.0f}, 1);
        CHECK(f.y_mm == -80.0f);
        CHECK(prev - f.x_mm == doctest::Approx(L / 100.0).epsilon(1e-3));  // constant speed
        prev = f.x_mm;
    }
}

TEST_CASE("swing: apex swing_height above the stance line, back to the front") {
    const FootPathConfig p = path_cfg();
    const FootTarget s0 = foot_target(p, 40.0f, 0.6f, PhaseState{false, 0.0f}, 1);
    const FootTarget mid = foot_target(p, 40.0f, 0.6f, PhaseState{false, 0.5f}, 1);
    const FootTarget s1 = foot_target(p, 40.0f, 0.6f, PhaseState{false, 1.0f}, 1);
    CHECK(s0.x_mm == doctest::Approx(4.0 - 20.0));
    CHECK(s1.x_mm == doctest::Approx(4.0 + 20.0));
    CHECK(mid.x_mm == doctest::Approx(4.0));
    CHECK(mid.y_mm == doctest::Approx(-80.0 + 15.0));
    double top = -1e9;
    for (int k = 0; k <= 1000; ++k) {
        const FootTarget f = foot_target(p, 40.0f, 0.6f, PhaseState{false, k / 1000.0f}, 1);
        top = std::max(top, double(f.y_mm));
        CHECK(f.y_mm >= -80.0f);
    }
    CHECK(top == doctest::Approx(-65.0));
}

TEST_CASE("position continuous at lift-off and touch-down, velocity too for psi >= 1/3") {
    const FootPathConfig p = path_cfg();
    for (float psi : {0.34f, 0.5f, 0.6f, 0.8f}) {
        CAPTURE(psi);
        const Gait g = leg0_gait(psi, 40.0f);
        const double lift = psi * 1000.0, touch = 1000.0;
        const double h = 0.05;                               // ms
        const double stance_speed = -40.0 / (psi * 1000.0);  // mm/ms
        for (double ts : {lift, touch}) {
            CAPTURE(ts);
            const FootTarget before = at(g, p, ts - h), on = at(g, p, ts), after = at(g, p, ts + h);
            // Position: jumps of at most one step's travel.
            CHECK(std::abs(double(after.x_mm) - before.x_mm) < 3 * h * std::abs(stance_speed) + 1e-3);
            CHECK(std::abs(double(after.y_mm) - before.y_mm) < 1e-3);
            // Velocity on both sides equals the stance speed; vertical velocity zero.
            const double v_before = (double(on.x_mm) - before.x_mm) / h;
            const double v_after = (double(after.x_mm) - on.x_mm) / h;
            CHECK(v_before == doctest::Approx(stance_speed).epsilon(0.02));
            CHECK(v_after == doctest::Approx(stance_speed).epsilon(0.02));
            CHECK(std::abs((double(after.y_mm) - before.y_mm) / (2 * h)) < 1e-2);
        }
    }
}

TEST_CASE("short duty: the swing tangent is capped at 2 L and the overshoot stays within 0.1212 L") {
    const FootPathConfig p = path_cfg();
    const float L = 60.0f;
    CHECK(swing_end_tangent_mm(L, 0.6f) == doctest::Approx(-L * 0.4 / 0.6));
    CHECK(swing_end_tangent_mm(L, 1.0f / 3.0f) == doctest::Approx(-2.0 * L));
    CHECK(swing_end_tangent_mm(L, 0.1f) == doctest::Approx(-2.0 * L));
    CHECK(swing_end_tangent_mm(L, 0.0f) == doctest::Approx(-2.0 * L));  // psi = 0: no division
    for (float psi : {0.0f, 0.05f, 0.13f, 0.3f}) {
        CAPTURE(psi);
        double lo = 1e9, hi = -1e9;
        for (int k = 0; k <= 2000; ++k) {
            const FootTarget f = foot_target(p, L, psi, PhaseState{false, k / 2000.0f}, 1);
            lo = std::min(lo, double(f.x_mm));
            hi = std::max(hi, double(f.x_mm));
        }
        CHECK(lo >= 4.0 - L / 2 - 0.1212 * L);
        CHECK(hi <= 4.0 + L / 2 + 0.1212 * L);
        CHECK(lo < 4.0 - L / 2 - 0.11 * L);  // the cap is reached: the overshoot is real
        // Numeric tangent at lift-off, in swing-progress units.
        const double ds = 1e-4;
        const FootTarget a = foot_target(p, L, psi, PhaseState{false, 0.0f}, 1);
        const FootTarget b = foot_target(p, L, psi, PhaseState{false, static_cast<float>(ds)}, 1);
        CHECK((double(b.x_mm) - a.x_mm) / ds == doctest::Approx(-2.0 * L).epsilon(0.01));
    }
}

TEST_CASE("zero stride: the foot steps in place") {
    const FootPathConfig p = path_cfg();
    for (int k = 0; k < 100; ++k) {
        const float s = k / 100.0f;
        CHECK(foot_target(p, 0.0f, 0.5f, PhaseState{true, s}, 1).x_mm == doctest::Approx(4.0));
        CHECK(foot_target(p, 0.0f, 0.5f, PhaseState{false, s}, 1).x_mm == doctest::Approx(4.0));
    }
}

TEST_CASE("direction -1 mirrors x about x_offset") {
    const FootPathConfig p = path_cfg();
    for (int k = 0; k < 50; ++k) {
        for (bool stance : {true, false}) {
            const PhaseState ph{stance, k / 50.0f};
            const FootTarget fw = foot_target(p, 35.0f, 0.4f, ph, 1);
            const FootTarget bw = foot_target(p, 35.0f, 0.4f, ph, -1);
            CHECK(bw.x_mm - 4.0f == doctest::Approx(-(fw.x_mm - 4.0f)).scale(1.0));
            CHECK(bw.y_mm == fw.y_mm);
        }
    }
    // Walking backward, the stance foot moves forward.
    CHECK(foot_target(p, 35.0f, 0.4f, PhaseState{true, 0.0f}, -1).x_mm == doctest::Approx(4.0 - 17.5));
}

// ---- The control tick's integer paths against the float/double definitions ---------------

TEST_CASE("foot_target_q within 0.01 mm of foot_target (stance and swing, both directions)") {
    const RobotConfig cfg = default_robot_config();
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> prog(0, 65535);
    for (float L : {0.0f, 10.0f, 35.0f, 60.0f}) {
        for (float psi : {0.0f, 0.15f, 0.3f, 0.56f, 0.95f, 1.0f}) {
            Gait g = reference::paper_active();
            g.stride_mm = L;
            for (int i = 0; i < 4; ++i) g.duty[i] = psi;
            FootPathQ pq;
            prepare_foot_path_q(geometry_to_wire(cfg), gait_to_wire(g), pq);
            for (int k = 0; k < 400; ++k) {
                const uint16_t s = static_cast<uint16_t>(k < 4 ? (k == 0   ? 0
                                                                  : k == 1 ? 65535
                                                                  : k == 2 ? 32768
                                                                           : 16384)
                                                               : prog(rng));
                for (bool stance : {true, false}) {
                    for (int8_t dir : {int8_t(1), int8_t(-1)}) {
                        const FootTargetQ tq = foot_target_q(pq, 2, PhaseQ{stance, s}, dir);
                        const FootTarget tf = foot_target(cfg.path, L, psi, PhaseState{stance, s / 65536.0f}, dir);
                        CAPTURE(L);
                        CAPTURE(psi);
                        CAPTURE(s);
                        CAPTURE(stance);
                        CHECK(std::fabs(tq.x_q8 / 256.0 - tf.x_mm) < 0.01);
                        CHECK(std::fabs(tq.y_q8 / 256.0 - tf.y_mm) < 0.01);
                    }
                }
            }
        }
    }
}

TEST_CASE("cmm_to_q8 rounds half away from zero over the wire's whole range") {
    CHECK(cmm_to_q8(100) == 256);
    CHECK(cmm_to_q8(-100) == -256);
    CHECK(cmm_to_q8(1) == 3);  // 2.56
    CHECK(cmm_to_q8(-1) == -3);
    for (int32_t v = -32768; v <= 65535; ++v) {
        const double exact = v * 2.56;
        CHECK(cmm_to_q8(v) == static_cast<int32_t>(exact < 0 ? -std::floor(-exact + 0.5) : std::floor(exact + 0.5)));
    }
}

TEST_CASE("swing_end_tangent_q8 is swing_end_tangent_mm in Q8") {
    for (uint16_t L : {0, 1, 1000, 3500, 6000}) {
        for (uint16_t psi = 0; psi <= 10000; psi = static_cast<uint16_t>(psi + 37)) {
            const double want = swing_end_tangent_mm(L / 100.0f, psi / 10000.0f) * 256.0;
            CAPTURE(L);
            CAPTURE(psi);
            // L rounded to Q8 (half a unit, times at most 2) plus the result's own rounding.
            CHECK(std::fabs(swing_end_tangent_q8(L, psi) - want) <= 1.5 + std::fabs(want) * 1e-5);
        }
    }
}
