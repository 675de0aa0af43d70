// SPEC 4: charge (mA*s) and energy (mJ) integrated from the current samples.
#include <doctest/doctest.h>

#include <limits>

#include "core/energy.h"

using namespace gl;

TEST_CASE("constant input: 7 s at 100 Hz of 250 mA and 1500 mW") {
    EnergyIntegrator e;
    e.reset();
    for (int k = 0; k < 700; ++k) e.add(Ina219::Sample{6000.0f, 250.0f, 1500.0f, false}, 0.01f);
    CHECK(e.samples() == 700);
    CHECK(e.charge_mas() == doctest::Approx(250.0 * 7.0).epsilon(1e-4));
    CHECK(e.energy_mj() == doctest::Approx(1500.0 * 7.0).epsilon(1e-4));
}

TEST_CASE("ramp input: rectangle sums match the closed form") {
    EnergyIntegrator e;
    // current k mA and power 2k mW for k = 1..500 at dt = 0.02 s.
    for (int k = 1; k <= 500; ++k)
        e.add(Ina219::Sample{5000.0f, float(k), 2.0f * k, false}, 0.02f);
    const double sum = 500.0 * 501.0 / 2.0;
    CHECK(e.charge_mas() == doctest::Approx(sum * 0.02).epsilon(1e-4));
    CHECK(e.energy_mj() == doctest::Approx(2 * sum * 0.02).epsilon(1e-4));
    CHECK(e.samples() == 500);
    e.reset();
    CHECK(e.charge_mas() == 0.0f);
    CHECK(e.energy_mj() == 0.0f);
    CHECK(e.samples() == 0);
}

TEST_CASE("negative current reduces the charge, bad samples are left out and counted") {
    EnergyIntegrator e;
    e.add(Ina219::Sample{5000.0f, 100.0f, 500.0f, false}, 0.01f);
    e.add(Ina219::Sample{5000.0f, -40.0f, 200.0f, false}, 0.01f);
    CHECK(e.charge_mas() == doctest::Approx(0.6));
    CHECK(e.energy_mj() == doctest::Approx(7.0));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    e.add(Ina219::Sample{5000.0f, 1e6f, 1e6f, true}, 0.01f);     // overflow
    e.add(Ina219::Sample{5000.0f, nan, 1.0f, false}, 0.01f);    // NaN current
    e.add(Ina219::Sample{5000.0f, 1.0f, 1.0f, false}, 0.0f);    // no time elapsed
    e.add(Ina219::Sample{5000.0f, 1.0f, 1.0f, false}, -0.01f);
    e.add(Ina219::Sample{5000.0f, 1.0f, 1.0f, false}, nan);
    CHECK(e.samples() == 2);
    CHECK(e.rejected() == 5);
    CHECK(e.charge_mas() == doctest::Approx(0.6));
}

TEST_CASE("the sample counter saturates instead of wrapping") {
    EnergyIntegrator e;
    for (int k = 0; k < 70000; ++k) e.add(Ina219::Sample{5000.0f, 1.0f, 1.0f, false}, 0.001f);
    CHECK(e.samples() == 0xFFFF);
    CHECK(e.charge_mas() == doctest::Approx(70.0).epsilon(1e-3));
}
