// The five-bar closed loops hold in the physics: with the servos commanded to the firmware IK's
// angles for a foot target, the simulated foot sits on that target (< 1 mm) and the two distal
// tips stay joined.
#include <doctest/doctest.h>

#include <cmath>

#include "core/five_bar_ik.h"
#include "core/motion.h"
#include "twin_test_util.h"

namespace {

struct Target {
    float x, y;
};

void command_feet(gl::twin::Twin& twin, const Target t[4]) {
    const auto& cfg = twin.options().robot;
    gl::FootTarget feet[4];
    for (int i = 0; i < 4; ++i) feet[i] = {t[i].x, t[i].y};
    float angles[9] = {};
    REQUIRE(gl::foot_pose(cfg, feet, 0.0f, angles) == gl::IkStatus::ok);
    uint16_t us[9];
    twin_test::pulses_for_angles(cfg, angles, us);
    twin.set_servo_pulses(us);
}

}  // namespace

TEST_CASE("static pose in the air: every foot within 1 mm of its IK target") {
    gl::twin::TwinOptions o;
    o.fixed_base = true;  // no ground load: the loop geometry alone
    gl::twin::Twin twin(o);
    const Target poses[3][4] = {
        {{0, -80}, {0, -80}, {0, -80}, {0, -80}},
        {{17, -80}, {-17, -80}, {10, -70}, {-10, -90}},
        {{-20, -95}, {20, -65}, {5, -85}, {-5, -75}},
    };
    for (const auto& pose : poses) {
        command_feet(twin, pose);
        twin.reset_pose(300, 200, 0, 0.0);
        twin.step(0.6);
        const auto feet = twin.feet();
        for (int leg = 0; leg < 4; ++leg) {
            CAPTURE(leg);
            CHECK(std::fabs(feet[leg].leg_x_mm - pose[leg].x) < 1.0);
            CHECK(std::fabs(feet[leg].leg_y_mm - pose[leg].y) < 1.0);
            CHECK(feet[leg].closure_gap_mm < 0.1);
        }
    }
}

TEST_CASE("static pose standing on the floor: the loops hold under the robot's weight") {
    gl::twin::Twin twin;
    const Target stand[4] = {{5, -80}, {-5, -80}, {5, -80}, {-5, -80}};
    command_feet(twin, stand);
    twin.reset_pose(300, 200, 0, 1.0);
    const auto feet = twin.feet();
    for (int leg = 0; leg < 4; ++leg) {
        CAPTURE(leg);
        CHECK(feet[leg].contact);
        CHECK(std::fabs(feet[leg].leg_x_mm - stand[leg].x) < 1.0);
        CHECK(std::fabs(feet[leg].leg_y_mm - stand[leg].y) < 1.0);
        CHECK(feet[leg].closure_gap_mm < 0.1);
        CHECK(feet[leg].z_mm == doctest::Approx(twin.options().body.foot_radius_mm).epsilon(0.25));
    }
}

TEST_CASE("moving a target moves the simulated foot by the same amount") {
    gl::twin::TwinOptions o;
    o.fixed_base = true;
    gl::twin::Twin twin(o);
    const Target a[4] = {{0, -80}, {0, -80}, {0, -80}, {0, -80}};
    const Target b[4] = {{15, -80}, {15, -80}, {15, -80}, {15, -80}};
    command_feet(twin, a);
    twin.reset_pose(300, 200, 0, 0.3);
    const double x0 = twin.feet()[1].leg_x_mm;
    command_feet(twin, b);  // a 15 mm step command: the servos' speed limit makes it take time
    twin.step(0.01);
    const double x_early = twin.feet()[1].leg_x_mm;
    twin.step(0.5);
    CHECK(twin.feet()[1].leg_x_mm - x0 == doctest::Approx(15.0).epsilon(0.05));
    CHECK(x_early - x0 < 10.0);  // not teleported: 10 ms is far too short at 60 deg / 0.1 s
}
