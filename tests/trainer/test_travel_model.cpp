// How a gait carries the robot (trainer/travel_model.h): measured from synthetic tracks whose
// arc, stride and sway are known, merged over walks, and predicted back.
#include <doctest/doctest.h>
#include <cmath>
#include "trainer/travel_model.h"

using namespace gl::trainer;

namespace {

// A track at 30 fps of a robot that starts at (x0, y0) going at angle a0, turns `turn` per
// cycle of period_s, moves stride per cycle, and sways sideways by sway_mm * sin(2 pi t / T).
Track arc_track(double x0, double y0, double a0, double turn, double stride, double period_s, double cycles,
                double sway_mm = 0) {
    Track t;
    const int n = static_cast<int>(cycles * period_s * 30);
    for (int i = 0; i <= n; ++i) {
        const double ts = i / 30.0;
        const double c = ts / period_s;  // cycles walked
        // Integrate the heading a0 + turn * c exactly: position along the arc.
        double x = x0, y = y0;
        if (std::abs(turn) < 1e-12) {
            x += stride * c * std::cos(a0);
            y += stride * c * std::sin(a0);
        } else {
            const double r = stride / turn;
            x += r * (std::sin(a0 + turn * c) - std::sin(a0));
            y -= r * (std::cos(a0 + turn * c) - std::cos(a0));
        }
        const double a = a0 + turn * c;
        const double s = sway_mm * std::sin(2 * M_PI * c);
        t.push_back({10.0 + ts, x - s * std::sin(a), y + s * std::cos(a), true});
    }
    return t;
}

}  // namespace

TEST_CASE("travel: a straight walk gives its angle and stride, a still one says nothing") {
    const Track t = arc_track(200, 200, 0.5, 0, 30, 0.6, 7);
    const TravelMeasurement m = measure_travel(t, 0.6);
    REQUIRE(m.ok);
    CHECK(m.cycles == 7);
    CHECK(m.start_angle_rad == doctest::Approx(0.5).epsilon(0.01));
    CHECK(m.turn_rad_per_cycle == doctest::Approx(0).scale(1).epsilon(0.002));
    CHECK(m.stride_mm == doctest::Approx(30).epsilon(0.02));
    CHECK(m.sway_mm == doctest::Approx(0).scale(1).epsilon(0.5));

    Track still;
    for (int i = 0; i < 120; ++i) still.push_back({i / 30.0, 300 + 0.3 * (i % 3), 200, true});
    CHECK_FALSE(measure_travel(still, 0.6).ok);
}

TEST_CASE("travel: a curving walk gives its turn per cycle and the angle it started at, and its sway") {
    const double turn = 5 * M_PI / 180;
    const Track t = arc_track(150, 250, -0.2, turn, 40, 0.5, 7, 8);
    const TravelMeasurement m = measure_travel(t, 0.5);
    REQUIRE(m.ok);
    CHECK(m.turn_rad_per_cycle == doctest::Approx(turn).epsilon(0.05));
    CHECK(m.start_angle_rad == doctest::Approx(-0.2).epsilon(0.05));
    CHECK(m.stride_mm == doctest::Approx(40).epsilon(0.03));
    CHECK(m.sway_mm > 6);
    CHECK(m.sway_mm < 10);

    // The model made from it predicts the end of the walk within a few mm.
    TravelModel model;
    model.add(m.start_angle_rad - 0.0, m.turn_rad_per_cycle, m.stride_mm, m.sway_mm);
    const auto p = predict_path(model, 150, 250, 0, 1, 7);  // heading 0, forward: travel = the angle
    REQUIRE(p.size() == 8);
    CHECK(std::hypot(p.back().x_mm - t.back().x_mm, p.back().y_mm - t.back().y_mm) < 6);
}

TEST_CASE("travel: a walk shorter than a cycle gives its chord, a walk with a gap is measured up to it") {
    const Track part = arc_track(300, 200, 1.0, 0, 50, 1.2, 0.8);
    const TravelMeasurement m = measure_travel(part, 1.2);
    REQUIRE(m.ok);
    CHECK(m.start_angle_rad == doctest::Approx(1.0).epsilon(0.01));
    Track gap = arc_track(300, 200, 0, 0, 30, 0.6, 7);
    for (auto& s : gap)
        if (s.t_s > 10 + 2.1 && s.t_s < 10 + 2.7) s.valid = false;  // the LED lost for 0.6 s
    const TravelMeasurement g = measure_travel(gap, 0.6);
    REQUIRE(g.ok);
    CHECK(g.cycles == 3);
    CHECK(g.start_angle_rad == doctest::Approx(0).scale(1).epsilon(0.01));
}

TEST_CASE(
    "travel model: bends near +-pi average to pi, the first trial replaces a probe, stride and sway keep the largest") {
    TravelModel m;
    m.add(M_PI - 0.1, 0.02, 30, -1, false);  // a gait probe
    CHECK(m.known);
    CHECK_FALSE(m.from_trial);
    CHECK(m.sway_mm < 0);
    m.add(-M_PI + 0.1, 0.0, 25, 6);  // the first trial: bend and turn are its own
    CHECK(m.from_trial);
    CHECK(m.walks == 1);
    CHECK(m.start_bend_rad == doctest::Approx(-M_PI + 0.1));
    CHECK(m.turn_rad_per_cycle == 0);
    CHECK(m.stride_mm == 30);  // the probe's stride still counts
    CHECK(m.sway_mm == 6);
    m.add(M_PI - 0.1, 0.01, 28, 4);
    CHECK(m.walks == 2);
    CHECK(std::abs(std::remainder(m.start_bend_rad - M_PI, 2 * M_PI)) < 1e-9);  // not 0
    CHECK(m.bend_spread_rad == doctest::Approx(0.2));
    CHECK(m.turn_rad_per_cycle == doctest::Approx(0.005));
    CHECK(m.stride_mm == 30);
    CHECK(m.sway_mm == 6);
}
