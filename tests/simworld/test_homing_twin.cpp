// Homing in the twin (trainer/homing.h over the serial link, rig/link_trial_robot.h): from each
// corner of the arena, facing a different way, the robot walks itself into the west start zone
// with the homing gait, steering on the camera, in simulated time.
#include <doctest/doctest.h>

#include <cmath>

#include "rig/link_trial_robot.h"
#include "rig/sim_clock.h"
#include "sim_test_util.h"
#include "trainer/homing.h"

using namespace gl;
using namespace simtest;

TEST_CASE("homing in the twin: from each arena corner into the start zone") {
    struct Corner {
        double x, y, heading;
    };
    // LED positions 130 mm from two walls (the robot's nose ~35 mm from them), facing along,
    // across and diagonally into the arena.
    const Corner corners[4] = {{130, 130, 0.8}, {470, 130, M_PI / 2}, {470, 270, M_PI}, {130, 270, -2.4}};
    for (const Corner& c : corners) {
        CAPTURE(c.x);
        CAPTURE(c.y);
        simworld::SimWorldOptions o = fast_options(true);
        o.start_x_mm = c.x;
        o.start_y_mm = c.y;
        o.start_heading_rad = c.heading;
        simworld::SimWorld w(o);
        w.start();
        auto client = connect(w);
        rig::SimClock clock(w);
        rig::LinkTrialRobotOptions ro;
        ro.clock = &clock;
        ro.keepalive_always = true;
        rig::LinkTrialRobot robot(*client, o.robot, ro);
        robot.upload_robot();
        trainer::HomingParams p;
        p.can_steer = true;
        trainer::HomingWalk walk(robot, w.poses(), trainer::named_gait("trot"), p, trainer::HomingBudget{},
                                 [&robot](double l, double r) { robot.set_steering(l, r); });
        trainer::RobotPose pose = walk.locate();
        trainer::HomingResult probe;
        // Probe the way the robot faces into the arena (the session tries the other way when a
        // wall is in front).
        walk.probe(pose, probe, 2);
        trainer::HomingTarget zone;
        zone.x_mm = 160;
        zone.y_mm = 200;
        zone.tol_x_mm = 25;
        zone.tol_y_mm = 40;
        zone.heading_rad = 0;
        zone.heading_tol_rad = 0.3;
        const trainer::HomingResult r = walk.run(pose, zone);
        const twin::LedPose truth = w.led_truth();
        MESSAGE("from (", c.x, ", ", c.y, ") facing ", c.heading, " rad: ", r.legs, " legs, ", r.time_s, " s, ",
                r.energy_mj, " mJ, ", r.distance_mm, " mm; ends at (", truth.x_mm, ", ", truth.y_mm, ") facing ",
                truth.heading_rad, (r.success ? "" : "; failed: "), r.reason);
        CHECK(r.success);
        CHECK(std::abs(truth.x_mm - zone.x_mm) <= zone.tol_x_mm + 5);  // the camera's error, a few mm
        CHECK(std::abs(truth.y_mm - zone.y_mm) <= zone.tol_y_mm + 5);
        CHECK(std::abs(std::remainder(truth.heading_rad, M_PI)) < 0.5);  // along x, either way
        CHECK(r.time_s < trainer::HomingBudget{}.max_time_s);
        CHECK_FALSE(w.stats().fallen);
        CHECK(w.take_interventions().empty());  // nobody carried it
        client->set_keepalive(false);
    }
}
