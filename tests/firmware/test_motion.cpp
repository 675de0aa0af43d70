// The whole-robot pose: scheduler + foot path + IK agree with FK; defaults are spec §1's.
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "core/defaults.h"
#include "core/gait_scheduler.h"
#include "core/motion.h"
#include "core/servo_map.h"
#include "integer_reference.h"
#include "core/wire_convert.h"

using namespace gl;

namespace {
Gait active_gait() {
    // spec §3 active-back final gait (790 ms, ...), stride 35 mm.
    return Gait{790.0f, {0.58f, 0.13f, 0.13f, 0.20f, 0.08f}, {0.56f, 0.30f, 0.43f, 0.52f, 0.50f}, 35.0f};
}
}  // namespace

TEST_CASE("default_robot_config holds the spec §1 defaults") {
    const RobotConfig c = default_robot_config();
    CHECK(c.robot_id == 1);
    CHECK(c.leg.axis_separation_mm == 35.0f);
    CHECK(c.leg.crank_mm == 42.0f);
    CHECK(c.leg.distal_mm == 68.0f);
    CHECK(c.leg.singularity_margin_deg == 5.0f);
    CHECK(c.path.stance_height_mm == 80.0f);
    CHECK(c.path.swing_height_mm == 15.0f);
    CHECK(c.path.x_offset_mm == 0.0f);
    CHECK(c.path.back_amplitude_deg == 20.0f);
    CHECK(c.max_slew_deg_per_s == 600.0f);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        CHECK(c.servo[i].centre_us == 1500);
        CHECK(c.servo[i].direction == 1);
        CHECK(c.servo[i].us_per_rad == doctest::Approx(636.62).epsilon(1e-5));
        CHECK(c.servo[i].min_us == 600);
        CHECK(c.servo[i].max_us == 2400);
    }
    CHECK(c.servo[kBackServo].zero_angle_rad == 0.0f);
    // Leg zeros: the joint angles of the standing foot (0, -80).
    float x, y;
    for (uint8_t leg = 0; leg < kLegCount; ++leg) {
        REQUIRE(five_bar_fk(c.leg, c.servo[2 * leg].zero_angle_rad, c.servo[2 * leg + 1].zero_angle_rad, x, y));
        CHECK(x == doctest::Approx(0.0).scale(1.0).epsilon(1e-4));
        CHECK(y == doctest::Approx(-80.0).epsilon(1e-5));
    }
    // Front elbow ahead: its zero angle points forward-down, the rear one backward-down.
    CHECK(std::cos(c.servo[0].zero_angle_rad) > 0.0);
    CHECK(std::cos(c.servo[1].zero_angle_rad) < 0.0);
}

TEST_CASE("gait_pose: every leg's angles reproduce its foot target through FK") {
    const RobotConfig cfg = default_robot_config();
    const Gait g = active_gait();
    for (int8_t dir : {int8_t(1), int8_t(-1)}) {
        for (float t = 0.0f; t < 2 * 790.0f; t += 3.7f) {
            float angles[hal::kServoCount];
            REQUIRE(gait_pose(g, cfg, t, dir, angles) == IkStatus::ok);
            for (uint8_t leg = 0; leg < kLegCount; ++leg) {
                const FootTarget want = foot_target(cfg.path, g.stride_mm, g.duty[leg], leg_phase(g, leg, t), dir);
                float x, y;
                REQUIRE(five_bar_fk(cfg.leg, angles[2 * leg], angles[2 * leg + 1], x, y));
                CHECK(std::hypot(x - want.x_mm, y - want.y_mm) < 0.01);
            }
            CHECK(angles[kBackServo] == back_bend_rad(g, cfg.path, t));
        }
    }
}

TEST_CASE("foot_pose: the standing pose is all centre pulses, a failing leg is left untouched") {
    const RobotConfig cfg = default_robot_config();
    FootTarget feet[kLegCount] = {{0, -80}, {0, -80}, {0, -80}, {0, -80}};
    float angles[hal::kServoCount];
    REQUIRE(foot_pose(cfg, feet, 0.0f, angles) == IkStatus::ok);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) CHECK(angle_to_pulse_us(cfg.servo[i], angles[i]) == 1500);
    for (float& a : angles) a = 42.0f;
    feet[1] = FootTarget{0.0f, -200.0f};
    feet[3] = FootTarget{NAN, -80.0f};
    CHECK(foot_pose(cfg, feet, 0.1f, angles) == IkStatus::out_of_reach_front);  // leg 1 first
    CHECK(angles[2] == 42.0f);
    CHECK(angles[3] == 42.0f);
    CHECK(angles[6] == 42.0f);
    CHECK(angles[7] == 42.0f);
    CHECK(angles[0] != 42.0f);
    CHECK(angles[4] != 42.0f);
    CHECK(angles[kBackServo] == 0.1f);
}

// ---- The control tick's integer paths against the float/double definitions ---------------

TEST_CASE("back_pose_q follows back_bend_rad, flat back for psi_b = 0") {
    RobotConfig cfg = default_robot_config();
    cfg.path.back_amplitude_deg = 30.0f;
    Gait g = reference::paper_active();
    MotionPlanQ m;
    REQUIRE(prepare_motion_q(gait_to_wire(g), geometry_to_wire(cfg), m));
    const double amp = 30.0 * reference::kPi / 180.0;
    for (int t = 0; t < 790; t += 1) {
        const uint16_t cyc = static_cast<uint16_t>(std::floor(t / 790.0 * 65536.0));
        const double want = back_bend_rad(g, cfg.path, static_cast<float>(t));
        CAPTURE(t);
        // sin^2 table (2e-4 of A) plus the phase rounding (slope <= pi A / psi_b per cycle).
        CHECK(std::fabs(back_pose_q(m, cyc) / 65536.0 - want) <
              amp * (2e-4 + reference::kPi / 0.5 * 3.0 / 65536.0) + 2.0 / 65536.0);
    }
    g.duty[4] = 0.0f;
    REQUIRE(prepare_motion_q(gait_to_wire(g), geometry_to_wire(cfg), m));
    for (int c = 0; c < 65536; c += 257) CHECK(back_pose_q(m, static_cast<uint16_t>(c)) == 0);
    // The largest valid amplitude (90 deg) at the peak does not overflow.
    cfg.path.back_amplitude_deg = 90.0f;
    g = reference::paper_active();
    REQUIRE(prepare_motion_q(gait_to_wire(g), geometry_to_wire(cfg), m));
    int32_t peak = 0;
    for (int c = 0; c < 65536; ++c) peak = std::max(peak, back_pose_q(m, static_cast<uint16_t>(c)));
    CHECK(std::fabs(peak / 65536.0 - reference::kPi / 2) < 2e-4);
}

TEST_CASE("leg_pose_q and back_pose_q give gait_pose's pulses within 1 us over the paper gaits") {
    // The float reference is the configuration the wire records stand for.
    const FirmwareConfig fw = to_firmware_config(default_robot_config());
    const RobotConfig cfg = from_firmware_config(fw);
    FiveBarSolverQ ik;
    const Gait gaits[2] = {reference::paper_active(),
                           Gait{950.0f, {0.61f, 0.31f, 0.11f, 0.26f, 0.0f}, {0.46f, 0.42f, 0.0f, 0.96f, 0.0f}, 35.0f}};
    int worst = 0, differ = 0, n = 0;
    for (const Gait& g : gaits) {
        MotionPlanQ m;
        REQUIRE(prepare_motion_q(gait_to_wire(g), fw.geometry, m));
        const uint32_t T_us = static_cast<uint32_t>(g.period_ms * 1000.0f);
        for (int8_t dir : {int8_t(1), int8_t(-1)}) {
            for (uint32_t t_us = 0; t_us < 2 * T_us; t_us += 2500) {
                float angles[9];
                REQUIRE(gait_pose(g, cfg, t_us / 1000.0f, dir, angles) == IkStatus::ok);
                uint16_t done = 0;
                const uint16_t cyc = cycle_q16(m.gait, t_us, done);
                CHECK(done == t_us / T_us);
                for (uint8_t leg = 0; leg < 4; ++leg) {
                    int32_t f = 0, r = 0;
                    REQUIRE(leg_pose_q(m, ik, leg_geometry(fw.geometry), leg, cyc, dir, f, r) == IkStatus::ok);
                    const int32_t q[2] = {f, r};
                    for (int j = 0; j < 2; ++j) {
                        const uint8_t ch = static_cast<uint8_t>(2 * leg + j);
                        const int d = int(angle_q16_to_pulse_us(fw.servo[ch], prepare_servo_map(fw.servo[ch]), q[j])) -
                                      int(angle_to_pulse_us(cfg.servo[ch], angles[ch]));
                        worst = std::max(worst, std::abs(d));
                        differ += d != 0;
                        ++n;
                    }
                }
                const int d =
                    int(angle_q16_to_pulse_us(fw.servo[8], prepare_servo_map(fw.servo[8]), back_pose_q(m, cyc))) -
                    int(angle_to_pulse_us(cfg.servo[8], angles[8]));
                worst = std::max(worst, std::abs(d));
            }
        }
    }
    CHECK(worst <= 1);
    CHECK(differ * 20 < n);  // a 1 us rounding flip in under 5 % of the pulses
}
