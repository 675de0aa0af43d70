// Homing between trials (trainer/homing.h) and the trial planner (trainer/trial_planner.h),
// against a kinematic robot in the 600 x 400 mm arena.
#include <doctest/doctest.h>
#include <cmath>
#include "kinematic_robot.h"
#include "trainer/homing.h"
#include "trainer/trial_planner.h"

using namespace gl::trainer;
using gl::trainer::test::KinematicRobot;

namespace {

BoundaryGuard arena_guard() {
    BoundaryGuard g;
    g.enabled = true;
    g.margin_mm = 110;
    return g;
}

HomingTarget west_zone() {
    HomingTarget z;
    z.x_mm = 160;
    z.y_mm = 200;
    z.tol_x_mm = 25;
    z.tol_y_mm = 40;
    z.heading_rad = 0;
    z.heading_tol_rad = 0.3;
    return z;
}

double axis_error(double axis, double heading) { return std::abs(std::remainder(axis - heading, M_PI)); }

}  // namespace

TEST_CASE("planner: the room along a heading ends at the guard's margin") {
    const BoundaryGuard g = arena_guard();  // usable x 110..490, y 110..290
    CHECK(room_mm(g, 300, 200, 0) == doctest::Approx(190));
    CHECK(room_mm(g, 300, 200, M_PI) == doctest::Approx(190));
    CHECK(room_mm(g, 300, 200, M_PI / 2) == doctest::Approx(90));
    CHECK(room_mm(g, 150, 200, M_PI / 4) == doctest::Approx(90 * std::sqrt(2.0)));
    CHECK(room_mm(g, 100, 200, 0) == doctest::Approx(380));  // inside the margin: from its edge
    CHECK(room_mm(g, 100, 200, M_PI) == 0);                  // ... and none outwards
}

TEST_CASE("planner: a trial goes the preferred way when it fits, else the other, else home first") {
    const BoundaryGuard g = arena_guard();
    PlannerConfig cfg;
    RobotPose p{150, 200, true, 0};  // west end, facing +x: 340 mm ahead, 40 behind
    TrialPlan a = plan_trial(g, p, 250, 1, cfg);
    CHECK(a.kind == TrialPlan::Kind::go);
    CHECK(a.direction == 1);
    TrialPlan b = plan_trial(g, p, 250, -1, cfg);  // backward preferred, but only forward fits
    CHECK(b.kind == TrialPlan::Kind::go);
    CHECK(b.direction == 1);
    CHECK(b.room_forward_mm == doctest::Approx(340));
    // From the centre neither 280 mm way fits: home to the nearer start zone.
    RobotPose c{280, 200, true, M_PI};  // facing -x, a little west of the centre
    TrialPlan h = plan_trial(g, c, 250, 1, cfg);
    REQUIRE(h.kind == TrialPlan::Kind::home);
    CHECK(h.target.x_mm < 300);  // the west zone
    CHECK(h.target.heading_rad == doctest::Approx(M_PI));
    // From the west zone, facing -x, the trial towards +x is backward; and it fits there.
    CHECK(h.direction == -1);
    RobotPose there{h.target.x_mm, h.target.y_mm, true, M_PI};
    TrialPlan t = plan_trial(g, there, 250, h.direction, cfg);
    CHECK(t.kind == TrialPlan::Kind::go);
    CHECK(t.direction == -1);
    CHECK(plan_trial(g, RobotPose{300, 200, false, 0}, 100, 1, cfg).kind == TrialPlan::Kind::probe);
}

TEST_CASE("planner: the expected distance comes from the gait's scored trials, else from 7 L") {
    Genes g = named_gait("trot");  // L = 35 mm
    PlannerConfig cfg;
    CHECK(expected_distance_mm(g, 7, {}, cfg) == doctest::Approx(245));
    CHECK(expected_distance_mm(g, 7, {120, 180, 150}, cfg) == doctest::Approx(180 * 1.15));
}

TEST_CASE("homing controller: walks towards the zone, turns when it lies across, arrives aligned") {
    HomingParams p;
    p.can_steer = true;
    const HomingTarget z = west_zone();
    // Facing +x with the zone behind: walk backward.
    HomingStep s = next_homing_step({400, 200, true, 0}, z, p);
    CHECK(s.kind == HomingStep::Kind::walk);
    CHECK(s.direction == -1);
    CHECK(s.left_pct == 100);
    CHECK(s.right_pct == 100);
    // Facing +y with the zone to the west: turn in place.
    s = next_homing_step({400, 200, true, M_PI / 2}, z, p);
    CHECK(s.kind == HomingStep::Kind::turn);
    CHECK(s.left_pct == -s.right_pct);
    // Zone ahead and to the left (forward walk): the right side strides longer.
    s = next_homing_step({400, 150, true, M_PI - 0.3}, z, p);
    CHECK(s.kind == HomingStep::Kind::walk);
    CHECK(s.direction == 1);
    CHECK(s.right_pct > s.left_pct);
    // In the zone facing -x: aligned with the x axis, arrived.
    CHECK(next_homing_step({165, 210, true, M_PI - 0.1}, z, p).kind == HomingStep::Kind::arrived);
    // In the zone but across the axis: turn.
    CHECK(next_homing_step({165, 210, true, 1.0}, z, p).kind == HomingStep::Kind::turn);
    // Without steering: only along the heading.
    p.can_steer = false;
    s = next_homing_step({400, 260, true, 0}, z, p);
    CHECK(s.kind == HomingStep::Kind::walk);
    CHECK(s.direction == -1);
    CHECK(next_homing_step({170, 260, true, 0}, z, p).kind == HomingStep::Kind::arrived);
}

TEST_CASE("homing walk: from each corner of the arena into the west start zone, facing along x") {
    const double corners[4][2] = {{120, 120}, {480, 120}, {480, 280}, {120, 280}};
    const double headings[3] = {0.4, 2.2, -1.9};
    for (const auto& c : corners)
        for (double h0 : headings) {
            KinematicRobot bot;
            bot.x = c[0];
            bot.y = c[1];
            bot.heading = h0;
            bot.drift_rad_per_cycle = 0.03;  // a gait that curves a little
            HomingParams p;
            p.can_steer = true;
            HomingWalk walk(bot, bot, named_gait("trot"), p, HomingBudget{},
                            [&](double l, double r) { bot.set_steering(l, r); });
            RobotPose pose = walk.locate();
            HomingResult probe;
            walk.probe(pose, probe, 2);
            REQUIRE(pose.heading_known);
            const HomingTarget z = west_zone();
            HomingResult r = walk.run(pose, z);
            CAPTURE(c[0]);
            CAPTURE(c[1]);
            CAPTURE(h0);
            CAPTURE(r.reason);
            CHECK(r.success);
            CHECK(z.contains(bot.x, bot.y));
            CHECK(axis_error(0, bot.heading) < 0.3 + 0.1);  // the estimate's tolerance plus its error
            CHECK(r.time_s < HomingBudget{}.max_time_s);
            CHECK(r.energy_mj > 0);
            CHECK(r.legs > 0);
            CHECK(r.distance_mm > 0);
        }
}

TEST_CASE("homing walk: without steering it corrects along the heading only") {
    KinematicRobot bot;
    bot.x = 420;
    bot.y = 230;
    bot.heading = 0.05;
    HomingWalk walk(bot, bot, named_gait("trot"), HomingParams{}, HomingBudget{});
    RobotPose pose = walk.locate();
    pose.heading_known = true;
    pose.heading_rad = 0.05;
    HomingResult r = walk.run(pose, west_zone());
    CHECK(r.success);
    CHECK(std::abs(bot.x - 160) <= 25 + 2);
    CHECK(bot.y == doctest::Approx(230).epsilon(0.1));  // y not corrected
}

TEST_CASE("homing walk: a robot that does not move fails as stuck, a slow one spends its time budget") {
    KinematicRobot bot;
    bot.x = 420;
    bot.stuck = true;
    HomingParams p;
    p.can_steer = true;
    HomingWalk walk(bot, bot, named_gait("trot"), p, HomingBudget{},
                    [&](double l, double r) { bot.set_steering(l, r); });
    RobotPose pose = walk.locate();
    pose.heading_known = true;
    HomingResult r = walk.run(pose, west_zone());
    CHECK_FALSE(r.success);
    CHECK(r.reason.rfind("stuck", 0) == 0);
    CHECK(r.legs == 2);

    // The time budget: a target the robot cannot reach at this pace.
    KinematicRobot slow;
    slow.x = 480;
    slow.stride_mm = 12;
    HomingBudget b;
    b.max_time_s = 5;
    HomingWalk w2(slow, slow, named_gait("trot"), p, b, [&](double l, double rr) { slow.set_steering(l, rr); });
    RobotPose p2 = w2.locate();
    p2.heading_known = true;
    HomingResult r2 = w2.run(p2, west_zone());
    CHECK_FALSE(r2.success);
    CHECK(r2.reason.rfind("budget", 0) == 0);
    CHECK(r2.time_s >= 5);
}
