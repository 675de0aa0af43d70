// The twin's own five-bar geometry (double precision, used to build and place the model)
// agrees with the firmware's IK and FK: same frame, same branch.
#include <doctest/doctest.h>

#include <cmath>

#include "core/defaults.h"
#include "core/five_bar_ik.h"
#include "twin/five_bar_pose.h"

TEST_CASE("twin five-bar pose matches the firmware IK over the stride") {
    const gl::RobotConfig cfg = gl::default_robot_config();
    int checked = 0;
    for (double x = -25; x <= 25; x += 5) {
        for (double y = -95; y <= -60; y += 5) {
            float tf = 0, tr = 0;
            if (gl::five_bar_ik(cfg.leg, static_cast<float>(x), static_cast<float>(y), tf, tr) != gl::IkStatus::ok)
                continue;
            auto p = gl::twin::five_bar_pose_from_foot(cfg.leg, x, y);
            REQUIRE(p.has_value());
            CHECK(p->theta_front == doctest::Approx(tf).epsilon(1e-4));
            CHECK(p->theta_rear == doctest::Approx(tr).epsilon(1e-4));
            ++checked;
        }
    }
    CHECK(checked > 40);
}

TEST_CASE("twin five-bar forward pose inverts the foot pose and matches the firmware FK") {
    const gl::RobotConfig cfg = gl::default_robot_config();
    auto p = gl::twin::five_bar_pose_from_foot(cfg.leg, 12.0, -75.0);
    REQUIRE(p.has_value());
    auto back = gl::twin::five_bar_pose_from_motors(cfg.leg, p->theta_front, p->theta_rear);
    REQUIRE(back.has_value());
    CHECK(back->foot_x_mm == doctest::Approx(12.0).epsilon(1e-9));
    CHECK(back->foot_y_mm == doctest::Approx(-75.0).epsilon(1e-9));
    float fx = 0, fy = 0;
    REQUIRE(gl::five_bar_fk(cfg.leg, static_cast<float>(p->theta_front), static_cast<float>(p->theta_rear), fx, fy));
    CHECK(fx == doctest::Approx(12.0).epsilon(1e-3));
    CHECK(fy == doctest::Approx(-75.0).epsilon(1e-4));
}

TEST_CASE("out-of-reach feet give no pose") {
    const gl::RobotConfig cfg = gl::default_robot_config();
    CHECK_FALSE(gl::twin::five_bar_pose_from_foot(cfg.leg, 0.0, -120.0).has_value());  // > crank + distal
    CHECK_FALSE(gl::twin::five_bar_pose_from_foot(cfg.leg, 0.0, -10.0).has_value());   // < distal - crank
}
