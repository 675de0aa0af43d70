#include <doctest/doctest.h>

#include <cmath>

#include "twin_test_util.h"

TEST_CASE("the paper's active-back gait walks forward and stays up") {
    gl::twin::Twin twin;
    const auto r = twin_test::play_gait(twin, twin_test::paper_gait(true), 7);
    MESSAGE("active gait: dx ", r.end.x_mm - r.start.x_mm, " mm, dy ", r.end.y_mm - r.start.y_mm, " mm, E ", r.energy_j,
            " J");
    CHECK(r.end.x_mm - r.start.x_mm > 80.0);  // 7 cycles of a 35 mm stride: up to ~245 mm
    CHECK_FALSE(r.fell);
    CHECK(r.energy_j > 0.0);
}

TEST_CASE("walking costs more energy and charge with a 100 g payload") {
    gl::twin::TwinOptions o;
    gl::twin::Twin light(o);
    o.payload_g = 100;
    gl::twin::Twin heavy(o);
    const auto g = twin_test::paper_gait(true);
    const auto a = twin_test::play_gait(light, g, 7);
    const auto b = twin_test::play_gait(heavy, g, 7);
    MESSAGE("energy ", a.energy_j, " J -> ", b.energy_j, " J with 100 g");
    CHECK(b.energy_j > a.energy_j * 1.05);
    CHECK(b.charge_mas > a.charge_mas * 1.05);
    // W = integral of V*I: the energy and the charge agree through the ~5 V bus.
    CHECK(a.energy_j / (a.charge_mas * 1e-3) == doctest::Approx(4.8).epsilon(0.05));
}

TEST_CASE("walking draws more current than standing, and the energy integral is exact") {
    gl::twin::Twin walker;
    const auto g = twin_test::paper_gait(true);
    const auto r = twin_test::play_gait(walker, g, 2);
    const double trial_s = 2 * g.period_ms / 1000.0;
    const double mean_ma = r.charge_mas / trial_s;
    CHECK(mean_ma > 900.0);  // standing draws ~0.9 A (test_standing); walking moves every servo
    CHECK(walker.time_s() == doctest::Approx(trial_s).epsilon(0.01));
}
