// spec §3 validity: every bad gene is named, the path must be reachable, the paper's gaits pass.
#include <doctest/doctest.h>

#include <initializer_list>
#include <limits>
#include <string>

#include "core/defaults.h"
#include "core/gait_validation.h"
#include "core/wire_convert.h"

using namespace gl;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// The paper prints G in percent with T in centiseconds (spec §3); L is the nominal 35 mm stride.
Gait from_paper(const float v[11], float stride_mm = 35.0f) {
    Gait g{};
    g.period_ms = v[0] * 10.0f;
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = v[1 + 2 * i] / 100.0f;
        g.duty[i] = v[2 + 2 * i] / 100.0f;
    }
    g.stride_mm = stride_mm;
    return g;
}

const float kActive[11] = {79, 58, 56, 13, 30, 13, 43, 20, 52, 8, 50};
const float kPassive[11] = {95, 61, 46, 31, 42, 11, 0, 26, 96, 0, 0};

// Sets gene `index` (spec §3 order) of g.
void set_gene(Gait& g, uint8_t index, float v) {
    if (index == 0) g.period_ms = v;
    else if (index == 11) g.stride_mm = v;
    else if (index % 2 == 1) g.phase[(index - 1) / 2] = v;
    else g.duty[(index - 2) / 2] = v;
}

}  // namespace

TEST_CASE("the paper's active and passive final gaits validate with the defaults") {
    const RobotConfig cfg = default_robot_config();
    for (const float* v : {kActive, kPassive}) {
        const ParamCheck c = validate_gait(from_paper(v), cfg);
        CHECK(c.ok);
        CHECK(c.param_index == kParamNone);
        CHECK(c.ik == IkStatus::ok);
    }
    // Still valid at the longest stride of the search bounds (50 mm) and at the validity limit.
    CHECK(validate_gait(from_paper(kActive, 50.0f), cfg).ok);
    CHECK(validate_gait(from_paper(kPassive, 60.0f), cfg).ok);
}

TEST_CASE("each bad gene is named by its index, NaN and inf included") {
    const RobotConfig cfg = default_robot_config();
    const Gait good = from_paper(kActive);
    struct Bad {
        uint8_t gene;
        float value;
    };
    const Bad bads[] = {
        {0, 99.0f}, {0, 5001.0f}, {0, kNan},   {0, kInf},  {0, -kInf},
        {0, 0.0f},  {11, 60.5f},  {11, -0.1f}, {11, kNan}, {11, kInf},
    };
    for (const Bad& b : bads) {
        Gait g = good;
        set_gene(g, b.gene, b.value);
        CAPTURE(int(b.gene));
        CAPTURE(b.value);
        const ParamCheck c = validate_gait(g, cfg);
        CHECK_FALSE(c.ok);
        CHECK(int(c.param_index) == int(b.gene));
    }
    for (uint8_t i = 0; i < 5; ++i) {
        for (float v : {1.0f, -0.01f, 1.5f, kNan, kInf, -kInf}) {
            Gait g = good;
            g.phase[i] = v;
            CAPTURE(int(i));
            CAPTURE(v);
            const ParamCheck c = validate_gait(g, cfg);
            CHECK_FALSE(c.ok);
            CHECK(int(c.param_index) == 1 + 2 * i);
        }
        for (float v : {1.0001f, -0.01f, kNan, kInf, -kInf}) {
            Gait g = good;
            g.duty[i] = v;
            CAPTURE(int(i));
            CAPTURE(v);
            const ParamCheck c = validate_gait(g, cfg);
            CHECK_FALSE(c.ok);
            CHECK(int(c.param_index) == 2 + 2 * i);
        }
    }
    CHECK(param_phase_index(3) == 7);
    CHECK(param_duty_index(3) == 8);
}

TEST_CASE("validity boundaries are inclusive where spec §3 says so") {
    const RobotConfig cfg = default_robot_config();
    const Gait good = from_paper(kActive);
    struct Edge {
        uint8_t gene;
        float value;
    };
    for (const Edge e : {Edge{0, 100.0f}, Edge{0, 5000.0f}, Edge{11, 0.0f}, Edge{11, 60.0f}}) {
        Gait g = good;
        set_gene(g, e.gene, e.value);
        CAPTURE(e.value);
        CHECK(validate_gait(g, cfg).ok);
    }
    Gait g = good;
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = 0.0f;
        g.duty[i] = i % 2 ? 0.0f : 1.0f;
    }
    CHECK(validate_gait(g, cfg).ok);
    g.phase[2] = 0.99999f;
    CHECK(validate_gait(g, cfg).ok);
}

TEST_CASE("an unreachable foot path is rejected as gene 12 with the IK's reason") {
    const Gait wide = from_paper(kActive, 60.0f);
    // Feet hung low: the stride ends (+-30 mm, -100 mm) are beyond the far motor's reach.
    RobotConfig low = default_robot_config();
    low.path.stance_height_mm = 100.0f;
    const ParamCheck c = validate_gait(wide, low);
    CHECK_FALSE(c.ok);
    CHECK(int(c.param_index) == kParamPath);
    CHECK((c.ik == IkStatus::out_of_reach_front || c.ik == IkStatus::out_of_reach_rear));
    // Feet pulled up close to the axes: the path enters the dead zone around a motor (closer
    // than the 26.4 mm inner edge of the annulus).
    RobotConfig high = default_robot_config();
    high.path.stance_height_mm = 30.0f;
    high.path.swing_height_mm = 10.0f;
    const ParamCheck h = validate_gait(wide, high);
    CHECK_FALSE(h.ok);
    CHECK(int(h.param_index) == kParamPath);
    CHECK(h.ik != IkStatus::ok);
    MESSAGE("low: " << std::string(ik_status_name(c.ik)) << ", high: " << std::string(ik_status_name(h.ik)));
    // The same robots accept a short stride: the rejection is about the path, not the robot.
    CHECK(validate_gait(from_paper(kActive, 10.0f), low).ok);
}

TEST_CASE("the swing overshoot is part of the checked path") {
    // Pick the stance height where the stride ends at L = 50 are just reachable: a short duty
    // (capped tangent, overshoot 0.121 L) must then fail while a long duty passes.
    RobotConfig cfg = default_robot_config();
    Gait g = from_paper(kActive, 50.0f);
    for (int i = 0; i < 4; ++i) g.duty[i] = 0.8f;
    float h = 80.0f;
    while (h < 110.0f && validate_gait(g, cfg).ok) {
        h += 0.25f;
        cfg.path.stance_height_mm = h;
    }
    cfg.path.stance_height_mm = h - 0.5f;
    REQUIRE(validate_gait(g, cfg).ok);
    for (int i = 0; i < 4; ++i) g.duty[i] = 0.15f;
    const ParamCheck c = validate_gait(g, cfg);
    CHECK_FALSE(c.ok);
    CHECK(int(c.param_index) == kParamPath);
}

TEST_CASE("geometry validation") {
    const RobotConfig d = default_robot_config();
    CHECK(validate_geometry(d.leg, d.path));
    auto bad_leg = [&](auto mutate) {
        FiveBarGeometry l = d.leg;
        FootPathConfig p = d.path;
        mutate(l, p);
        return !validate_geometry(l, p);
    };
    CHECK(bad_leg([](FiveBarGeometry& l, FootPathConfig&) { l.crank_mm = kNan; }));
    CHECK(bad_leg([](FiveBarGeometry& l, FootPathConfig&) { l.distal_mm = 0.0f; }));
    CHECK(bad_leg([](FiveBarGeometry& l, FootPathConfig&) { l.axis_separation_mm = -35.0f; }));
    CHECK(bad_leg([](FiveBarGeometry& l, FootPathConfig&) { l.singularity_margin_deg = -1.0f; }));
    CHECK(bad_leg([](FiveBarGeometry& l, FootPathConfig&) { l.singularity_margin_deg = 45.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.stance_height_mm = 0.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.stance_height_mm = 150.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.swing_height_mm = 80.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.swing_height_mm = -1.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.x_offset_mm = kInf; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.x_offset_mm = 60.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.back_amplitude_deg = 91.0f; }));
    CHECK(bad_leg([](FiveBarGeometry&, FootPathConfig& p) { p.back_amplitude_deg = kNan; }));
}

TEST_CASE("servo calibration validation") {
    const ServoCalibration d = default_robot_config().servo[0];
    CHECK(validate_servo_calibration(d));
    auto bad = [&](auto mutate) {
        ServoCalibration c = d;
        mutate(c);
        return !validate_servo_calibration(c);
    };
    CHECK(bad([](ServoCalibration& c) { c.direction = 0; }));
    CHECK(bad([](ServoCalibration& c) { c.direction = 2; }));
    CHECK(bad([](ServoCalibration& c) { c.min_us = 499; }));
    CHECK(bad([](ServoCalibration& c) { c.max_us = 2501; }));
    CHECK(bad([](ServoCalibration& c) {
        c.min_us = 1600;
        c.max_us = 1600;
        c.centre_us = 1600;
    }));
    CHECK(bad([](ServoCalibration& c) { c.centre_us = 2450; }));
    CHECK(bad([](ServoCalibration& c) { c.centre_us = 599; }));
    CHECK(bad([](ServoCalibration& c) { c.us_per_rad = 0.0f; }));
    CHECK(bad([](ServoCalibration& c) { c.us_per_rad = kNan; }));
    CHECK(bad([](ServoCalibration& c) { c.us_per_rad = kInf; }));
    CHECK(bad([](ServoCalibration& c) { c.zero_angle_rad = kNan; }));
    ServoCalibration edge = d;
    edge.min_us = 500;
    edge.max_us = 2500;
    edge.centre_us = 500;
    edge.direction = -1;
    CHECK(validate_servo_calibration(edge));
}

// ---- The firmware's checks on the wire records ----------------------------------------------

TEST_CASE("check_geometry names the offending GeometryWire field, unreachable poses as 5 with the IK's reason") {
    FirmwareConfig fw;
    default_firmware_config(fw);
    const proto::GeometryWire d = fw.geometry;
    CHECK(check_geometry(d).ok);
    struct Case {
        const char* what;
        void (*mutate)(proto::GeometryWire&);
        uint8_t param;
        bool unreachable;
    };
    const Case cases[] = {
        {"zero separation", [](proto::GeometryWire& g) { g.axis_separation_cmm = 0; }, 1, false},
        {"zero crank", [](proto::GeometryWire& g) { g.crank_cmm = 0; }, 2, false},
        {"zero distal", [](proto::GeometryWire& g) { g.distal_cmm = 0; }, 3, false},
        {"margin 45 deg", [](proto::GeometryWire& g) { g.singularity_margin_cdeg = 4500; }, 4, false},
        {"zero stance height", [](proto::GeometryWire& g) { g.stance_height_cmm = 0; }, 5, false},
        {"swing as high as the stance", [](proto::GeometryWire& g) { g.swing_height_cmm = g.stance_height_cmm; }, 6,
         false},
        {"back amplitude 90.01 deg", [](proto::GeometryWire& g) { g.back_amplitude_cdeg = 9001; }, 8, false},
        {"slew 9 deg/s", [](proto::GeometryWire& g) { g.max_slew_deg_s = 9; }, 9, false},
        {"slew 3001 deg/s", [](proto::GeometryWire& g) { g.max_slew_deg_s = 3001; }, 9, false},
        {"stance 150 mm below the axes", [](proto::GeometryWire& g) { g.stance_height_cmm = 15000; }, 5, true},
        {"x offset 60 mm", [](proto::GeometryWire& g) { g.x_offset_cmm = 6000; }, 5, true},
        {"motors 250 mm apart", [](proto::GeometryWire& g) { g.axis_separation_cmm = 25000; }, 5, true},
    };
    for (const Case& c : cases) {
        proto::GeometryWire g = d;
        c.mutate(g);
        const ParamCheck pc = check_geometry(g);
        CAPTURE(c.what);
        CHECK_FALSE(pc.ok);
        CHECK(pc.param_index == c.param);
        CHECK((pc.ik != IkStatus::ok) == c.unreachable);
    }
    // The edges that are still valid.
    proto::GeometryWire g = d;
    g.singularity_margin_cdeg = 4499;
    g.back_amplitude_cdeg = 9000;
    g.max_slew_deg_s = 10;
    CHECK(check_geometry(g).ok);
    g.max_slew_deg_s = 3000;
    g.swing_height_cmm = 0;
    CHECK(check_geometry(g).ok);
}

TEST_CASE("check_servo_calibration names the offending ServoCalWire field") {
    FirmwareConfig fw;
    default_firmware_config(fw);
    const proto::ServoCalWire d = fw.servo[3];
    CHECK(check_servo_calibration(d) == kParamNone);
    auto first_bad = [&](auto mutate) {
        proto::ServoCalWire c = d;
        mutate(c);
        return check_servo_calibration(c);
    };
    CHECK(first_bad([](proto::ServoCalWire& c) { c.index = 9; }) == 0);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.min_us = 499; }) == 5);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.min_us = c.max_us; }) == 5);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.max_us = 2501; }) == 6);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.centre_us = 599; }) == 1);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.centre_us = 2401; }) == 1);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.direction = 0; }) == 2);
    CHECK(first_bad([](proto::ServoCalWire& c) { c.scale_dus_per_rad = 0; }) == 3);
    CHECK(first_bad([](proto::ServoCalWire& c) {
              c.min_us = 500;
              c.max_us = 2500;
              c.centre_us = 500;
          }) == kParamNone);
}

TEST_CASE(
    "the firmware's validate_gait on wire records: ranges in 1/10000 and 0.01 mm, the same verdicts as the host's") {
    FirmwareConfig fw;
    default_firmware_config(fw);
    const proto::GaitWire a = gait_to_wire(from_paper(kActive));
    CHECK(validate_gait(a, fw.geometry).ok);
    CHECK(validate_gait(gait_to_wire(from_paper(kPassive)), fw.geometry).ok);
    proto::GaitWire g = a;
    g.period_ms = 99;
    CHECK(validate_gait(g, fw.geometry).param_index == kParamPeriod);
    g = a;
    g.phase[3] = 10000;
    CHECK(validate_gait(g, fw.geometry).param_index == param_phase_index(3));
    g = a;
    g.duty[4] = 10001;
    CHECK(validate_gait(g, fw.geometry).param_index == kParamBackDuty);
    g = a;
    g.stride_cmm = 6001;
    CHECK(validate_gait(g, fw.geometry).param_index == kParamStride);
    g.stride_cmm = 6000;
    CHECK(validate_gait(g, fw.geometry).ok);
    // A geometry whose stance line is at the edge of the workspace: the path fails, gene 12.
    proto::GeometryWire low = fw.geometry;
    low.stance_height_cmm = 10600;
    low.swing_height_cmm = 500;
    const ParamCheck pc = validate_gait(a, low);
    CHECK_FALSE(pc.ok);
    CHECK(pc.param_index == kParamPath);
    CHECK(pc.ik != IkStatus::ok);
    // The host's float validate_gait gives the same verdict for the same records.
    RobotConfig host = from_firmware_config(fw);
    host.path.stance_height_mm = 106.0f;
    host.path.swing_height_mm = 5.0f;
    CHECK(validate_gait(from_paper(kActive), host).param_index == kParamPath);
}
