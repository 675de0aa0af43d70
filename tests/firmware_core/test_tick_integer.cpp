// The control tick's integer paths (prepared from the wire records the firmware holds) against
// the float/double definitions of SPEC 3-4 (and the float functions the host uses): cycle phase,
// leg phase, sin^2, foot path, back bend, servo map, slew step conversion, energy counter,
// INA219 raw conversions, whole-leg pose.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "core/defaults.h"
#include "core/energy.h"
#include "core/foot_path.h"
#include "core/gait_scheduler.h"
#include "core/motion.h"
#include "core/servo_map.h"
#include "core/wire_convert.h"

using namespace gl;

namespace {

constexpr double kPi = 3.14159265358979323846;

double frac(double x) { return x - std::floor(x); }

Gait paper_active() {
    return Gait{790.0f, {0.58f, 0.13f, 0.13f, 0.20f, 0.08f}, {0.56f, 0.30f, 0.43f, 0.52f, 0.50f}, 35.0f};
}

// Hooks a fake I2C bus to an Ina219 so begin() sets the default 3.2 A calibration.
struct EchoBus final : hal::I2c {
    uint16_t regs[6] = {};
    uint8_t ptr = 0;
    hal::I2cStatus transfer(uint8_t, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) override {
        if (tx_len >= 1) ptr = tx[0];
        if (tx_len == 3) regs[ptr] = static_cast<uint16_t>(tx[1] << 8 | tx[2]);
        if (rx_len == 2) {
            rx[0] = static_cast<uint8_t>(regs[ptr] >> 8);
            rx[1] = static_cast<uint8_t>(regs[ptr]);
        }
        return hal::I2cStatus::ok;
    }
};

}  // namespace

TEST_CASE("fraction_q16 is floor(r 65536 / d)") {
    std::mt19937 rng(1);
    std::uniform_int_distribution<uint32_t> dd(1, (1u << 31) - 1);
    for (int k = 0; k < 20000; ++k) {
        const uint32_t d = k < 100 ? static_cast<uint32_t>(k + 1) : dd(rng);
        const uint32_t r = std::uniform_int_distribution<uint32_t>(0, d - 1)(rng);
        CAPTURE(r);
        CAPTURE(d);
        CHECK(fraction_q16(r, d) == static_cast<uint16_t>((static_cast<uint64_t>(r) << 16) / d));
    }
    CHECK(fraction_q16(0, 5) == 0);
    CHECK(fraction_q16(4, 5) == 52428);
    CHECK(fraction_q16(65535, 65536) == 65535);
}

TEST_CASE("fraction16_q16 is fraction_q16 for every r < d <= 65536 tried") {
    std::mt19937 rng(5);
    std::uniform_int_distribution<uint32_t> dd(1, 65536);
    for (int k = 0; k < 200000; ++k) {
        // The edges (d = 1, 2, 65535, 65536; r = 0, d - 1, r with the top bit set), then random.
        const uint32_t edge_d[6] = {1, 2, 32769, 65535, 65536, 40000};
        const uint32_t d = k < 600 ? edge_d[k % 6] : dd(rng);
        const uint32_t r = k < 600 ? (k / 6 % 3 == 0 ? 0 : k / 6 % 3 == 1 ? d - 1 : (d - 1) / 2 + (d - 1) % 2)
                                   : std::uniform_int_distribution<uint32_t>(0, d - 1)(rng);
        CAPTURE(r);
        CAPTURE(d);
        REQUIRE(fraction16_q16(static_cast<uint16_t>(r), d) == fraction_q16(r, d));
    }
}

TEST_CASE("cycle_q16: frac(t/T) in Q16 and whole cycles, against double") {
    std::mt19937 rng(2);
    for (float T : {100.0f, 790.0f, 950.0f, 1234.0f, 5000.0f}) {
        Gait g = paper_active();
        g.period_ms = T;
        GaitQ q;
        REQUIRE(prepare_gait_q(gait_to_wire(g), q));
        CHECK(q.period_us == static_cast<uint32_t>(T * 1000.0f));
        std::uniform_int_distribution<uint32_t> tt(0, 0xFFFFFFFFu);
        for (int k = 0; k < 5000; ++k) {
            // Also exact multiples of T and the microseconds around them.
            const int32_t off[3] = {0, 1, -1};
            const uint32_t t = k < 30 ? static_cast<uint32_t>(k / 3) * q.period_us + static_cast<uint32_t>(off[k % 3]) : tt(rng);
            uint16_t n = 0;
            const uint16_t c = cycle_q16(q, t, n);
            const double exact = static_cast<double>(t) / (T * 1000.0);
            const double want_n = std::floor(exact);
            CAPTURE(t);
            CHECK(n == static_cast<uint16_t>(std::min(want_n, 65535.0)));
            CHECK(c == static_cast<uint16_t>(std::floor(frac(exact) * 65536.0)));
        }
    }
    // The wire carries whole milliseconds.
    Gait g = paper_active();
    g.period_ms = 790.06f;
    GaitQ q;
    REQUIRE(prepare_gait_q(gait_to_wire(g), q));
    CHECK(q.period_us == 790000u);
}

TEST_CASE("prepare_gait_q refuses what the validator refuses, converts 1/10000 to Q16") {
    GaitQ q{};
    const proto::GaitWire good = gait_to_wire(paper_active());
    proto::GaitWire g = good;
    g.period_ms = 99;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.period_ms = 5001;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.phase[2] = 10000;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.duty[4] = 10001;
    CHECK_FALSE(prepare_gait_q(g, q));
    g = good;
    g.phase[0] = 9999;
    g.duty[1] = 10000;
    g.duty[2] = 1;
    REQUIRE(prepare_gait_q(g, q));
    CHECK(q.phase_q16[0] == 65529);   // round(0.9999 * 65536)
    CHECK(q.duty_q16[1] == 65536);
    CHECK(q.duty_q16[2] == 7);        // round(6.5536)
    CHECK(q.period_us == 790000u);
    for (uint32_t v = 0; v <= 10000; ++v) CHECK(ten_thousandths_to_q16(static_cast<uint16_t>(v)) == static_cast<uint32_t>(std::floor(v * 6.5536 + 0.5)));
}

TEST_CASE("leg_phase_q against the SPEC 3 definition in double") {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> cyc(0, 65535);
    for (float psi : {0.0f, 1e-4f, 0.15f, 0.3f, 0.56f, 0.95f, 0.9999f, 1.0f}) {
        for (float phi : {0.0f, 0.13f, 0.58f, 0.999f}) {
            Gait g = paper_active();
            g.phase[1] = phi;
            g.duty[1] = psi;
            GaitQ q;
            REQUIRE(prepare_gait_q(gait_to_wire(g), q));   // these genes are exact in 1/10000
            for (int k = 0; k < 3000; ++k) {
                const uint16_t c = static_cast<uint16_t>(cyc(rng));
                const PhaseQ s = leg_phase_q(q, 1, c);
                const double p = frac(c / 65536.0 - static_cast<double>(phi));
                const double margin = 1.5 / 65536.0;  // phi and psi rounded to 1/65536
                CAPTURE(psi);
                CAPTURE(phi);
                CAPTURE(c);
                if (std::fabs(p - psi) < margin || p < margin || p > 1.0 - margin) continue;  // boundary
                const bool stance = p < psi;
                REQUIRE(s.stance == stance);
                const double want = stance ? p / psi : (p - psi) / (1.0 - psi);
                const double span = stance ? psi : 1.0 - psi;
                CHECK(std::fabs(s.progress_q16 / 65536.0 - want) <= margin / span + 1.0 / 65536.0);
            }
        }
    }
}

TEST_CASE("sin2_pi_q16: within 2e-4 of sin^2(pi s) everywhere, exact ends") {
    double worst = 0.0;
    for (uint32_t u = 0; u <= 65535; ++u) {
        const double s = std::sin(kPi * u / 65536.0);
        worst = std::max(worst, std::fabs(sin2_pi_q16(static_cast<uint16_t>(u)) / 65536.0 - s * s));
    }
    CHECK(worst < 2e-4);
    CHECK(sin2_pi_q16(0) == 0);
    CHECK(sin2_pi_q16(32768) == 65536);
    CHECK(sin2_pi_q16(16384) == 32768);
    for (uint32_t u = 1; u < 32768; u += 97) CHECK(sin2_pi_q16(static_cast<uint16_t>(u)) == sin2_pi_q16(static_cast<uint16_t>(65536 - u)));
}

TEST_CASE("foot_target_q within 0.01 mm of foot_target (stance and swing, both directions)") {
    const RobotConfig cfg = default_robot_config();
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> prog(0, 65535);
    for (float L : {0.0f, 10.0f, 35.0f, 60.0f}) {
        for (float psi : {0.0f, 0.15f, 0.3f, 0.56f, 0.95f, 1.0f}) {
            Gait g = paper_active();
            g.stride_mm = L;
            for (int i = 0; i < 4; ++i) g.duty[i] = psi;
            FootPathQ pq;
            prepare_foot_path_q(geometry_to_wire(cfg), gait_to_wire(g), pq);
            for (int k = 0; k < 400; ++k) {
                const uint16_t s = static_cast<uint16_t>(k < 4 ? (k == 0 ? 0 : k == 1 ? 65535 : k == 2 ? 32768 : 16384) : prog(rng));
                for (bool stance : {true, false}) {
                    for (int8_t dir : {int8_t(1), int8_t(-1)}) {
                        const FootTargetQ tq = foot_target_q(pq, 2, PhaseQ{stance, s}, dir);
                        const FootTarget tf = foot_target(cfg.path, L, psi, PhaseState{stance, s / 65536.0f}, dir);
                        CAPTURE(L);
                        CAPTURE(psi);
                        CAPTURE(s);
                        CAPTURE(stance);
                        CHECK(std::fabs(tq.x_q8 / 256.0 - tf.x_mm) < 0.01);
                        CHECK(std::fabs(tq.y_q8 / 256.0 - tf.y_mm) < 0.01);
                    }
                }
            }
        }
    }
}

TEST_CASE("cmm_to_q8 rounds half away from zero over the wire's whole range") {
    CHECK(cmm_to_q8(100) == 256);
    CHECK(cmm_to_q8(-100) == -256);
    CHECK(cmm_to_q8(1) == 3);      // 2.56
    CHECK(cmm_to_q8(-1) == -3);
    for (int32_t v = -32768; v <= 65535; ++v) {
        const double exact = v * 2.56;
        CHECK(cmm_to_q8(v) == static_cast<int32_t>(exact < 0 ? -std::floor(-exact + 0.5) : std::floor(exact + 0.5)));
    }
}

TEST_CASE("swing_end_tangent_q8 is swing_end_tangent_mm in Q8") {
    for (uint16_t L : {0, 1, 1000, 3500, 6000}) {
        for (uint16_t psi = 0; psi <= 10000; psi = static_cast<uint16_t>(psi + 37)) {
            const double want = swing_end_tangent_mm(L / 100.0f, psi / 10000.0f) * 256.0;
            CAPTURE(L);
            CAPTURE(psi);
            // L rounded to Q8 (half a unit, times at most 2) plus the result's own rounding.
            CHECK(std::fabs(swing_end_tangent_q8(L, psi) - want) <= 1.5 + std::fabs(want) * 1e-5);
        }
    }
}

TEST_CASE("back_pose_q follows back_bend_rad, flat back for psi_b = 0") {
    RobotConfig cfg = default_robot_config();
    cfg.path.back_amplitude_deg = 30.0f;
    Gait g = paper_active();
    MotionPlanQ m;
    REQUIRE(prepare_motion_q(gait_to_wire(g), geometry_to_wire(cfg), m));
    const double amp = 30.0 * kPi / 180.0;
    for (int t = 0; t < 790; t += 1) {
        const uint16_t cyc = static_cast<uint16_t>(std::floor(t / 790.0 * 65536.0));
        const double want = back_bend_rad(g, cfg.path, static_cast<float>(t));
        CAPTURE(t);
        // sin^2 table (2e-4 of A) plus the phase rounding (slope <= pi A / psi_b per cycle).
        CHECK(std::fabs(back_pose_q(m, cyc) / 65536.0 - want) < amp * (2e-4 + kPi / 0.5 * 3.0 / 65536.0) + 2.0 / 65536.0);
    }
    g.duty[4] = 0.0f;
    REQUIRE(prepare_motion_q(gait_to_wire(g), geometry_to_wire(cfg), m));
    for (int c = 0; c < 65536; c += 257) CHECK(back_pose_q(m, static_cast<uint16_t>(c)) == 0);
    // The largest valid amplitude (90 deg) at the peak does not overflow.
    cfg.path.back_amplitude_deg = 90.0f;
    g = paper_active();
    REQUIRE(prepare_motion_q(gait_to_wire(g), geometry_to_wire(cfg), m));
    int32_t peak = 0;
    for (int c = 0; c < 65536; ++c) peak = std::max(peak, back_pose_q(m, static_cast<uint16_t>(c)));
    CHECK(std::fabs(peak / 65536.0 - kPi / 2) < 2e-4);
}

TEST_CASE("angle_rad_to_q16 rounds to nearest, saturates, flags NaN") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> a(-7.0f, 7.0f);
    for (int k = 0; k < 20000; ++k) {
        const float v = a(rng);
        const double want = std::round(static_cast<double>(v) * 65536.0);
        CAPTURE(v);
        CHECK(std::fabs(angle_rad_to_q16(v) - want) <= 0.0);
    }
    CHECK(angle_rad_to_q16(0.0f) == 0);
    CHECK(angle_rad_to_q16(1e-30f) == 0);
    CHECK(angle_rad_to_q16(1e6f) == (1 << 29));
    CHECK(angle_rad_to_q16(-1e6f) == -(1 << 29));
    CHECK(angle_rad_to_q16(std::numeric_limits<float>::infinity()) == (1 << 29));
    CHECK(angle_rad_to_q16(-std::numeric_limits<float>::infinity()) == -(1 << 29));
    CHECK(angle_rad_to_q16(std::numeric_limits<float>::quiet_NaN()) == kAngleNanQ16);
}

TEST_CASE("cdeg_to_q16 rounds 0.01 deg to Q16 rad") {
    for (int32_t v = -32768; v <= 32768; ++v) {
        const double exact = v * kPi / 18000.0 * 65536.0;
        CAPTURE(v);
        CHECK(std::fabs(cdeg_to_q16(v) - exact) <= 0.5 + 1e-6 * std::fabs(exact));
    }
    CHECK(cdeg_to_q16(18000) == 205887);   // round(pi 65536)
    CHECK(cdeg_to_q16(-18000) == -205887);
}

TEST_CASE("angle_q16_to_pulse_us equals angle_to_pulse_us except near a rounding tie") {
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> angle(-6.5f, 6.5f);
    std::uniform_int_distribution<int> scale(1, 65535), zero(-32768, 32767), centre(500, 2500);
    const FirmwareConfig def = to_firmware_config(default_robot_config());
    int compared = 0;
    for (int k = 0; k < 40000; ++k) {
        proto::ServoCalWire w = def.servo[k % 9];
        if (k % 2) {  // a random calibration as SET_SERVO_CAL can make it
            w.scale_dus_per_rad = static_cast<uint16_t>(scale(rng));
            w.zero_cdeg = static_cast<int16_t>(zero(rng));
            w.direction = (k / 2) % 2 ? 1 : -1;
            w.min_us = static_cast<uint16_t>(std::min(centre(rng), 2400));
            w.max_us = static_cast<uint16_t>(std::max<int>(w.min_us + 1, centre(rng)));
            w.centre_us = static_cast<uint16_t>((w.min_us + w.max_us) / 2);
        }
        const ServoCalibration c = servo_cal_from_wire(w);   // what the host means by the record
        // Angles on the Q16 grid, so both functions see the same value.
        const int32_t q = angle_rad_to_q16(angle(rng));
        const float a = static_cast<float>(q / 65536.0);
        const ServoMapQ m = prepare_servo_map(w);
        const uint16_t got = angle_q16_to_pulse_us(w, m, q);
        const uint16_t want = angle_to_pulse_us(c, a);
        const double exact = c.centre_us + c.direction * static_cast<double>(c.us_per_rad) * (a - static_cast<double>(c.zero_angle_rad));
        // The stated bound: zero and scale rounded to Q16, plus the float's own rounding.
        const double tie = c.us_per_rad / 131072.0 + std::fabs(a - static_cast<double>(c.zero_angle_rad)) / 131072.0 + 1e-3;
        CAPTURE(exact);
        CAPTURE(tie);
        CHECK(got >= uint16_t(w.min_us));
        CHECK(got <= uint16_t(w.max_us));
        if (std::fabs(frac(exact) - 0.5) < tie) {
            CHECK(std::abs(int(got) - int(want)) <= 1);
        } else {
            CHECK(got == want);
            ++compared;
        }
    }
    CHECK(compared > 38000);
    proto::ServoCalWire w = def.servo[0];
    const ServoMapQ m = prepare_servo_map(w);
    CHECK(angle_q16_to_pulse_us(w, m, kAngleNanQ16) == uint16_t(w.centre_us));
    CHECK(angle_q16_to_pulse_us(w, m, 1 << 29) == uint16_t(w.direction > 0 ? w.max_us : w.min_us));
    CHECK(angle_q16_to_pulse_us(w, m, -(1 << 29)) == uint16_t(w.direction > 0 ? w.min_us : w.max_us));
    // A zero scale holds the centre; min > max never exceeds max.
    w.scale_dus_per_rad = 0;
    CHECK(angle_q16_to_pulse_us(w, prepare_servo_map(w), 12345) == uint16_t(w.centre_us));
    w = def.servo[0];
    w.min_us = 2000;
    w.max_us = 1000;
    CHECK(angle_q16_to_pulse_us(w, prepare_servo_map(w), 0) <= 1000);
}

TEST_CASE("slew_step_q8 from the wire's deg/s and 0.1 us/rad: floor of the 20 ms servo frame's limit in 1/256 us") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> speed(0, 65535), scale(0, 65535);
    for (int k = 0; k < 100000; ++k) {
        const uint16_t v = static_cast<uint16_t>(k < 3000 ? k : speed(rng));
        const uint16_t s = static_cast<uint16_t>(k < 3000 ? 6366 : scale(rng));
        const double exact = v * kPi / 180.0 * (s / 10.0) * (kServoFramePeriodUs * 1e-6) * 256.0;
        const uint32_t got = slew_step_q8(v, s);
        CAPTURE(v);
        CAPTURE(s);
        if (v == 0 || s == 0) {
            CHECK(got == 0);
        } else {
            // floor, give or take the constant's and the product's last bits
            CHECK(std::fabs(got - std::max(1.0, std::floor(exact))) <= 1.0 + exact * 2e-7);
        }
    }
    CHECK(slew_step_q8(600, 6366) == 34132);   // MG90S default: 133.3 us per frame
    CHECK(slew_step_q8(1, 1) == 1);            // 0.0045 / 256 us: at least one
}

TEST_CASE("slew_step_q8: floor of the limit in 1/256 us, at least 1, saturated, 0 = hold") {
    CHECK(slew_step_q8(66.67f) == static_cast<uint32_t>(66.67f * 256.0f));
    CHECK(slew_step_q8(0.3f) == 76);
    CHECK(slew_step_q8(1e-9f) == 1);
    CHECK(slew_step_q8(0.0f) == 0);
    CHECK(slew_step_q8(-1.0f) == 0);
    CHECK(slew_step_q8(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(slew_step_q8(std::numeric_limits<float>::infinity()) == 0);
    CHECK(slew_step_q8(1e9f) == 65535u * 256u);
    // The default MG90S limit: 600 deg/s at 636.6 us/rad, 10 ms ticks.
    const RobotConfig cfg = default_robot_config();
    const float per_tick = slew_step_us(cfg.max_slew_deg_per_s, cfg.servo[0], 10000);
    CHECK(std::fabs(slew_step_q8(per_tick) / 256.0 - per_tick) < 1.0 / 256.0);
    // step_q8 with that limit moves like step() with the float limit.
    SlewLimiter a, b;
    a.reset(1000);
    b.reset(1000);
    for (int k = 0; k < 50; ++k) CHECK(a.step(2400, per_tick) == b.step_q8(2400, slew_step_q8(per_tick)));
}

TEST_CASE("EnergyCounter: the SPEC 4 sums of the raw registers, exact for the 3.2 A calibration") {
    EchoBus bus;
    Ina219 ina(bus);
    REQUIRE(ina.begin());
    const double lsb = ina.current_lsb_ma();
    CHECK(lsb == 3.2 / 32768 * 1000);
    EnergyCounter e;
    e.reset(ina.current_lsb_ma(), 0.01f);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> cur(-32768, 32767), bus_v(0, 8191);
    double charge = 0, energy = 0;   // exact in double: sums of multiples of 2^-10
    int rejected = 0;
    for (int k = 0; k < 60000; ++k) {
        Ina219::RawSample s;
        s.current = static_cast<int16_t>(k < 30000 ? cur(rng) / 8 : cur(rng));
        const int v = k < 20000 ? 1250 : bus_v(rng);   // 5 V, then any bus voltage
        s.bus = static_cast<uint16_t>((v << 3) | (k % 97 == 0 ? 1 : 0));
        e.add(s);
        if (s.overflow()) {
            ++rejected;
            continue;
        }
        charge += s.current * lsb * 0.01 * 1000.0;
        energy += std::abs(s.current) * lsb * (v * 4.0 * 1e-3) * 0.01 * 1000.0;   // |I| mA * V * s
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
    CHECK(e.charge_uas() == 0);   // -0.9765625 uAs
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

TEST_CASE("Ina219 raw conversions: current_dma and the over-current limit match the float path") {
    EchoBus bus;
    Ina219 ina(bus);
    REQUIRE(ina.begin());
    for (int raw = -32768; raw <= 32767; ++raw) {
        const Ina219::Sample s = ina.to_sample(Ina219::RawSample{0, static_cast<int16_t>(raw)});
        const float dma = s.current_ma * 10.0f;
        const int want = dma > 32767.0f ? 32767 : dma < -32768.0f ? -32768 : static_cast<int>(dma);
        REQUIRE(ina.current_dma(static_cast<int16_t>(raw)) == want);
    }
    const int32_t lim = ina.raw_current_limit(3000.0f);
    CHECK(lim == 30720);
    for (int raw = 30000; raw <= 32767; ++raw)
        CHECK((raw > lim) == (ina.to_sample(Ina219::RawSample{0, static_cast<int16_t>(raw)}).current_ma > 3000.0f));
    CHECK(Ina219::RawSample{(4300 / 4) << 3 | 1, 0}.bus_mv() == 4300);
    CHECK(Ina219::RawSample{(4300 / 4) << 3 | 1, 0}.overflow());
    Ina219 none(bus);   // never begun: no limit
    CHECK(none.raw_current_limit(3000.0f) == 0x7FFFFFFF);
}

TEST_CASE("leg_pose_q and back_pose_q give gait_pose's pulses within 1 us over the paper gaits") {
    // The float reference is the configuration the wire records stand for.
    const FirmwareConfig fw = to_firmware_config(default_robot_config());
    const RobotConfig cfg = from_firmware_config(fw);
    const Gait gaits[2] = {paper_active(),
                           Gait{950.0f, {0.61f, 0.31f, 0.11f, 0.26f, 0.0f}, {0.46f, 0.42f, 0.0f, 0.96f, 0.0f}, 35.0f}};
    int worst = 0, differ = 0, n = 0;
    for (const Gait& g : gaits) {
        MotionPlanQ m;
        REQUIRE(prepare_motion_q(gait_to_wire(g), fw.geometry, m));
        const uint32_t T_us = static_cast<uint32_t>(g.period_ms * 1000.0f);
        for (int8_t dir : {int8_t(1), int8_t(-1)}) {
            for (uint32_t t_us = 0; t_us < 2 * T_us; t_us += 2500) {
                float angles[9];
                REQUIRE(gait_pose(g, cfg, t_us / 1000.0f, dir, angles) == IkStatus::ok);
                uint16_t done = 0;
                const uint16_t cyc = cycle_q16(m.gait, t_us, done);
                CHECK(done == t_us / T_us);
                for (uint8_t leg = 0; leg < 4; ++leg) {
                    int32_t f = 0, r = 0;
                    REQUIRE(leg_pose_q(m, leg_geometry(fw.geometry), leg, cyc, dir, f, r) == IkStatus::ok);
                    const int32_t q[2] = {f, r};
                    for (int j = 0; j < 2; ++j) {
                        const uint8_t ch = static_cast<uint8_t>(2 * leg + j);
                        const int d = int(angle_q16_to_pulse_us(fw.servo[ch], prepare_servo_map(fw.servo[ch]), q[j])) -
                                      int(angle_to_pulse_us(cfg.servo[ch], angles[ch]));
                        worst = std::max(worst, std::abs(d));
                        differ += d != 0;
                        ++n;
                    }
                }
                const int d = int(angle_q16_to_pulse_us(fw.servo[8], prepare_servo_map(fw.servo[8]), back_pose_q(m, cyc))) -
                              int(angle_to_pulse_us(cfg.servo[8], angles[8]));
                worst = std::max(worst, std::abs(d));
            }
        }
    }
    CHECK(worst <= 1);
    CHECK(differ * 20 < n);   // a 1 us rounding flip in under 5 % of the pulses
}
