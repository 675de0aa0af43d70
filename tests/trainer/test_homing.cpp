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

namespace {

// A gait that walks straight ahead: stride per cycle, both directions.
TravelModel straight(double stride_mm, double bend_rad = 0, double turn_rad = 0) {
    TravelModel m;
    m.add(bend_rad, turn_rad, stride_mm, 5);
    return m;
}

}  // namespace

TEST_CASE("planner: a trial goes the preferred way when it fits, else the other, else home first") {
    const BoundaryGuard g = arena_guard();  // usable x 110..490, y 110..290
    PlannerConfig cfg;
    const TravelModel m[2] = {straight(30), straight(30)};  // 7 cycles: 210 mm, + 20 slack
    RobotPose p{150, 200, true, 0};                         // west end, facing +x: 340 mm ahead, 40 behind
    TrialPlan a = plan_trial(g, p, m, 7, 1, cfg);
    CHECK(a.kind == TrialPlan::Kind::go);
    CHECK(a.direction == 1);
    TrialPlan b = plan_trial(g, p, m, 7, -1, cfg);  // backward preferred, but only forward fits
    CHECK(b.kind == TrialPlan::Kind::go);
    CHECK(b.direction == 1);
    // From the centre neither way fits: home to a spot the path fits from, the nearer end.
    RobotPose c{280, 200, true, M_PI};  // facing -x, a little west of the centre
    TrialPlan h = plan_trial(g, c, m, 7, 1, cfg);
    REQUIRE(h.kind == TrialPlan::Kind::home);
    CHECK(h.fits);
    CHECK(h.target.x_mm < 300);  // the west end, facing -x: the trial goes backward towards +x
    CHECK(std::abs(std::remainder(h.target.heading_rad - M_PI, 2 * M_PI)) < 0.05);
    CHECK(h.direction == -1);
    CHECK_FALSE(h.target.any_end);
    RobotPose there{h.target.x_mm, h.target.y_mm, true, h.target.heading_rad};
    TrialPlan t = plan_trial(g, there, m, 7, h.direction, cfg);
    CHECK(t.kind == TrialPlan::Kind::go);
    CHECK(t.direction == -1);
    // The corners of the spot and its heading tolerance fit too (what homing may end at).
    for (double dx : {-h.target.tol_x_mm, h.target.tol_x_mm})
        for (double dy : {-h.target.tol_y_mm, h.target.tol_y_mm})
            for (double dh : {-h.target.heading_tol_rad, h.target.heading_tol_rad}) {
                CAPTURE(dx);
                CAPTURE(dy);
                CAPTURE(dh);
                CHECK(path_fits(g, m[1], there.x_mm + dx, there.y_mm + dy, there.heading_rad + dh, -1, 7, cfg));
            }
    // Heading unknown: probe it; a gait that has not walked either way: a gait probe from the middle.
    const TravelModel none[2] = {};
    CHECK(plan_trial(g, RobotPose{300, 200, false, 0}, m, 7, 1, cfg).kind == TrialPlan::Kind::probe);
    TrialPlan gp = plan_trial(g, RobotPose{200, 150, true, 0}, none, 7, 1, cfg);
    CHECK(gp.kind == TrialPlan::Kind::gait_probe);
    CHECK(gp.target.contains(300, 200));
    CHECK_FALSE(gp.target.contains(200, 150));
}

TEST_CASE("planner: a gait that walks backwards under forward, or curves, is placed by its own path") {
    const BoundaryGuard g = arena_guard();
    PlannerConfig cfg;
    // Forward walks towards the robot's back (bend pi), 35 mm per cycle: 245 mm in 7 cycles.
    const TravelModel rev[2] = {straight(35, M_PI), TravelModel{}};
    RobotPose west{150, 200, true, 0};  // at the west end facing +x: its "forward" goes into the wall
    CHECK_FALSE(path_fits(g, rev[0], west.x_mm, west.y_mm, west.heading_rad, 1, 7, cfg));
    TrialPlan h = plan_trial(g, west, rev, 7, 1, cfg);
    REQUIRE(h.kind == TrialPlan::Kind::home);
    CHECK(h.direction == 1);  // the only direction it knows
    CHECK(h.fits);
    RobotPose there{h.target.x_mm, h.target.y_mm, true, h.target.heading_rad};
    CHECK(path_fits(g, rev[0], there.x_mm, there.y_mm, there.heading_rad, 1, 7, cfg));
    // Its path runs along the long axis: facing +x it walks -x, so it starts at the east end.
    const auto path = predict_path(rev[0], there.x_mm, there.y_mm, there.heading_rad, 1, 7);
    CHECK(std::abs(path.back().y_mm - path.front().y_mm) < 25);
    CHECK(std::abs(path.back().x_mm - path.front().x_mm) > 230);

    // A gait that turns 4 degrees a cycle (28 over the trial): the start is tilted so the chord
    // runs along the axis, and shifted across so the arc's bulge stays inside.
    const double turn = 4 * M_PI / 180;
    const TravelModel arc[2] = {straight(35, 0, turn), TravelModel{}};
    TrialPlan ha = plan_trial(g, RobotPose{300, 200, true, 0}, arc, 7, 1, cfg);
    REQUIRE(ha.kind == TrialPlan::Kind::home);
    REQUIRE(ha.fits);
    const auto ap = predict_path(arc[0], ha.target.x_mm, ha.target.y_mm, ha.target.heading_rad, 1, 7);
    const double chord = std::atan2(ap.back().y_mm - ap.front().y_mm, ap.back().x_mm - ap.front().x_mm);
    CHECK(std::abs(std::remainder(chord, M_PI)) < 0.3);
    for (const PathPoint& q : ap) {
        CHECK(q.y_mm > 110);
        CHECK(q.y_mm < 290);
    }

    // A path longer than the arena allows: no spot fits; the best one is still inside it.
    const TravelModel fast[2] = {straight(60), straight(60)};  // 420 mm
    TrialPlan hf = plan_trial(g, RobotPose{300, 200, true, 0}, fast, 7, 1, cfg);
    REQUIRE(hf.kind == TrialPlan::Kind::home);
    CHECK_FALSE(hf.fits);
    CHECK(hf.target.x_mm >= 110);
    CHECK(hf.target.x_mm <= 490);
    CHECK(hf.target.y_mm >= 110);
    CHECK(hf.target.y_mm <= 290);
}

TEST_CASE("planner: a gait that does not walk fits anywhere, a nominal model walks 7 L straight") {
    const BoundaryGuard g = arena_guard();
    PlannerConfig cfg;
    const TravelModel still[2] = {straight(0), TravelModel{}};
    CHECK(plan_trial(g, RobotPose{130, 130, true, 2.0}, still, 7, 1, cfg).kind == TrialPlan::Kind::go);
    const TravelModel n = nominal_travel(named_gait("trot"), cfg);  // L = 35 mm
    CHECK(n.stride_mm == doctest::Approx(35));
    CHECK(n.start_bend_rad == 0);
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
    // A spot whose heading has a sign: facing the other way is a half turn, not arrived.
    HomingTarget exact = z;
    exact.any_end = false;
    exact.heading_tol_rad = 0.05;
    HomingStep half = next_homing_step({165, 210, true, M_PI - 0.1}, exact, p);
    CHECK(half.kind == HomingStep::Kind::turn);
    CHECK(std::abs(half.expected_turn_rad) == doctest::Approx(p.max_cycles_per_leg * p.turn_rad_per_cycle));
    // Less than one cycle's turn: one cycle with the strides scaled down to it.
    HomingStep small = next_homing_step({165, 210, true, 0.15}, exact, p);
    REQUIRE(small.kind == HomingStep::Kind::turn);
    CHECK(small.cycles == 1);
    CHECK(small.left_pct == doctest::Approx(100 * 0.15 / p.turn_rad_per_cycle));
    CHECK(small.right_pct == -small.left_pct);
    CHECK(small.expected_turn_rad == doctest::Approx(-0.15));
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
