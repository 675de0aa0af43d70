// The analytic robot's steering (a differential drive, analytic_robot.h): straight is the
// unsteered track to the bit, 100/-100 turns in place, 100/40 curves, a change mid-trial bends the
// rest of the track, and every trial's end restores 100/100. The TrialRobot default refuses to steer.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "config/named_gaits.h"
#include "trainer/analytic_robot.h"

using namespace gl::trainer;

namespace {

Genes trot() {
    Genes g;
    const auto* ng = gl::config::find_named_gait("trot");
    REQUIRE(ng != nullptr);
    for (size_t k = 0; k < g.v.size(); ++k) g.v[k] = ng->genes[k];
    return g;
}

std::vector<gl::vision::PoseSample> track(AnalyticRobot& r, int cycles, double left = 100, double right = 100,
                                          int change_at = -1, double l2 = 100, double r2 = 100) {
    AnalyticRobotOptions o;
    o.jitter_mm = 0;
    r = AnalyticRobot(o);
    r.set_gait(trot());
    r.set_steering(left, right);
    r.start_trial(cycles, 1);
    std::vector<gl::vision::PoseSample> v;
    gl::vision::PoseSample s;
    while (r.next(s, 0)) {
        v.push_back(s);
        if (int(v.size()) == change_at) r.set_steering(l2, r2);
    }
    r.wait_trial_done(0);
    return v;
}

double dist(const gl::vision::PoseSample& a, const gl::vision::PoseSample& b) {
    return std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
}

}  // namespace

TEST_CASE("analytic robot: 100/100 is the unsteered track, 100/-100 turns in place, 100/40 curves right") {
    AnalyticRobot r;
    AnalyticRobotOptions o;
    o.jitter_mm = 0;
    AnalyticRobot plain(o);
    plain.set_gait(trot());
    plain.start_trial(6, 1);
    std::vector<gl::vision::PoseSample> unsteered;
    gl::vision::PoseSample s;
    while (plain.next(s, 0)) unsteered.push_back(s);

    const auto straight = track(r, 6);
    REQUIRE(straight.size() == unsteered.size());
    for (size_t i = 0; i < straight.size(); ++i) {
        CHECK(straight[i].x_mm == unsteered[i].x_mm);
        CHECK(straight[i].y_mm == unsteered[i].y_mm);
    }
    const double d_straight = dist(straight.front(), straight.back());
    CHECK(d_straight > 50);
    const auto spin = track(r, 6, 100, -100);
    CHECK(dist(spin.front(), spin.back()) < 1e-6);  // no forward speed: it only turns
    const auto curve = track(r, 6, 100, 40);
    const double d_curve = dist(curve.front(), curve.back());
    CHECK(d_curve < 0.7 * d_straight);  // mean speed 70 %, on an arc
    CHECK(d_curve > 0.4 * d_straight);
    // To the right of the straight line (clockwise: y falls in the arena's x-y frame).
    CHECK(curve.back().y_mm < straight.back().y_mm - 5);
    // The steering ended with the trial: the next one is straight again.
    r.start_trial(6, 1);
    std::vector<gl::vision::PoseSample> next;
    while (r.next(s, 0)) next.push_back(s);
    REQUIRE(next.size() == straight.size());
    CHECK(next.back().y_mm == doctest::Approx(straight.back().y_mm).epsilon(1e-3));
}

TEST_CASE("analytic robot: steering changed mid-trial bends only the rest of the track") {
    AnalyticRobot r;
    const auto straight = track(r, 6);
    const auto bent = track(r, 6, 100, 100, 40, 100, 0);
    REQUIRE(bent.size() == straight.size());
    for (size_t i = 0; i < 40; ++i) CHECK(bent[i].y_mm == straight[i].y_mm);
    CHECK(bent.back().y_mm < straight.back().y_mm - 5);
}

TEST_CASE("a TrialRobot that cannot steer accepts 100/100 only, and refuses a value out of range") {
    struct Plain : TrialRobot {
        void hold_start_pose(double) override {}
        void set_gait(const Genes&) override {}
        void start_trial(int, int) override {}
        TrialOutcome wait_trial_done(double) override { return {}; }
        void stop() noexcept override { ++stops; }
        int stops = 0;
    } p;
    CHECK_NOTHROW(p.set_steering(100, 100));
    CHECK_THROWS_WITH(p.set_steering(100, 50), "this robot cannot steer");
    CHECK_THROWS_AS(p.set_steering(101, 100), std::invalid_argument);
    p.release();  // without servos of its own: stops
    CHECK(p.stops == 1);
}
