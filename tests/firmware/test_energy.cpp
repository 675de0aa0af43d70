// spec §4: charge (mA*s) and energy (mJ) integrated from the current samples.
#include <doctest/doctest.h>

#include <limits>

#include "core/energy.h"
#include "integer_reference.h"
#include "core/ina219.h"
#include <random>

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
    for (int k = 1; k <= 500; ++k) e.add(Ina219::Sample{5000.0f, float(k), 2.0f * k, false}, 0.02f);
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
    e.add(Ina219::Sample{5000.0f, 1e6f, 1e6f, true}, 0.01f);  // overflow
    e.add(Ina219::Sample{5000.0f, nan, 1.0f, false}, 0.01f);  // NaN current
    e.add(Ina219::Sample{5000.0f, 1.0f, 1.0f, false}, 0.0f);  // no time elapsed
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

// ---- The control tick's integer paths against the float/double definitions ---------------

TEST_CASE("EnergyCounter: the spec §4 sums of the raw registers, exact for the 3.2 A calibration") {
    reference::EchoBus bus;
    Ina219 ina(bus);
    REQUIRE(ina.begin());
    const double lsb = ina.current_lsb_ma();
    CHECK(lsb == 3.2 / 32768 * 1000);
    EnergyCounter e;
    e.reset(ina.current_lsb_ma(), 0.01f);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> cur(-32768, 32767), bus_v(0, 8191);
    double charge = 0, energy = 0;  // exact in double: sums of multiples of 2^-10
    int rejected = 0;
    for (int k = 0; k < 60000; ++k) {
        Ina219::RawSample s;
        s.current = static_cast<int16_t>(k < 30000 ? cur(rng) / 8 : cur(rng));
        const int v = k < 20000 ? 1250 : bus_v(rng);  // 5 V, then any bus voltage
        s.bus = static_cast<uint16_t>((v << 3) | (k % 97 == 0 ? 1 : 0));
        e.add(s);
        if (s.overflow()) {
            ++rejected;
            continue;
        }
        charge += s.current * lsb * 0.01 * 1000.0;
        energy += std::abs(s.current) * lsb * (v * 4.0 * 1e-3) * 0.01 * 1000.0;  // |I| mA * V * s
        if (k % 1000 == 0 || k == 59999) {
            CAPTURE(k);
            CHECK(e.charge_uas() == static_cast<int32_t>(std::trunc(charge)));
            CHECK(e.energy_uj() == static_cast<int32_t>(std::min(std::trunc(energy), 2147483647.0)));
        }
    }
    CHECK(e.samples() == 60000 - rejected);
    CHECK(e.rejected() == rejected);
    // Negative totals truncate toward zero, like the float integrator's conversion.
    e.reset(ina.current_lsb_ma(), 0.01f);
    e.add(Ina219::RawSample{1250 << 3, -1});
    CHECK(e.charge_uas() == 0);  // -0.9765625 uAs
    e.add(Ina219::RawSample{1250 << 3, -2});
    CHECK(e.charge_uas() == -2);  // -2.9296875 uAs
    CHECK(e.energy_uj() == 14);   // |I| V: (1 + 2) * 1250 / 256 = 14.6 uJ, energy never falls
    // Saturation instead of wrapping.
    for (int k = 0; k < 40000; ++k) e.add(Ina219::RawSample{8191 << 3, 32767});
    CHECK(e.energy_uj() == 2147483647);
    CHECK(e.charge_uas() == static_cast<int32_t>(std::trunc((32767.0 * 40000 - 3) * 0.9765625)));
    // The float integrator on the same samples agrees (within its float rounding).
    EnergyIntegrator f;
    EnergyCounter c;
    f.reset();
    c.reset(ina.current_lsb_ma(), 0.01f);
    for (int k = 0; k < 300; ++k) {
        const Ina219::RawSample s{static_cast<uint16_t>((1250 + k) << 3), static_cast<int16_t>(2000 + k)};
        f.add(ina.to_sample(s), 0.01f);
        c.add(s);
    }
    CHECK(std::fabs(c.charge_uas() - f.charge_mas() * 1000.0) <= 2.0);
    CHECK(std::fabs(c.energy_uj() - f.energy_mj() * 1000.0) <= 0.0001 * f.energy_mj() * 1000.0);
}
