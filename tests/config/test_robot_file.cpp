#include <doctest/doctest.h>
#include <cmath>
#include "config/config_error.h"
#include "config/homing_settings.h"
#include "config/robot_file.h"
#include "core/defaults.h"

using namespace gl::config;

namespace {
void check_same(const gl::RobotConfig& a, const gl::RobotConfig& b) {
    CHECK(a.robot_id == b.robot_id);
    CHECK(a.leg.axis_separation_mm == b.leg.axis_separation_mm);
    CHECK(a.leg.crank_mm == b.leg.crank_mm);
    CHECK(a.leg.distal_mm == b.leg.distal_mm);
    CHECK(a.leg.singularity_margin_deg == b.leg.singularity_margin_deg);
    CHECK(a.path.stance_height_mm == b.path.stance_height_mm);
    CHECK(a.path.swing_height_mm == b.path.swing_height_mm);
    CHECK(a.path.back_amplitude_deg == b.path.back_amplitude_deg);
    CHECK(a.max_slew_deg_per_s == b.max_slew_deg_per_s);
    for (int i = 0; i < gl::hal::kServoCount; ++i) {
        CHECK(a.servo[i].centre_us == b.servo[i].centre_us);
        CHECK(a.servo[i].direction == b.servo[i].direction);
        CHECK(a.servo[i].zero_angle_rad == doctest::Approx(b.servo[i].zero_angle_rad).epsilon(1e-6));
        CHECK(a.servo[i].min_us == b.servo[i].min_us);
        CHECK(a.servo[i].max_us == b.servo[i].max_us);
    }
}
}  // namespace

TEST_CASE("config/robot.toml equals the firmware defaults") {
    check_same(load_robot_file(GAITLAB_SOURCE_DIR "/config/robot.toml"), gl::default_robot_config());
}

TEST_CASE("an empty robot file gives the firmware defaults") {
    check_same(load_robot_text("", "empty.toml"), gl::default_robot_config());
}

TEST_CASE("robot file overrides geometry and servo calibration") {
    auto c = load_robot_text(R"(
robot_id = 7
[path]
stance_height_mm = 70
[[servo]]
channel = 3
direction = -1
min_us = 700
[[servo]]
channel = 8
zero_angle_rad = 0.1
)",
                             "r.toml");
    auto d = gl::default_robot_config();
    CHECK(c.robot_id == 7);
    CHECK(c.path.stance_height_mm == 70);
    CHECK(c.servo[3].direction == -1);
    CHECK(c.servo[3].min_us == 700);
    CHECK(c.servo[3].max_us == 2400);
    CHECK(c.servo[8].zero_angle_rad == doctest::Approx(0.1));
    // The standing pose moved up, so the leg servos' zero angles were re-derived.
    CHECK(std::fabs(c.servo[0].zero_angle_rad - d.servo[0].zero_angle_rad) > 0.01);
    CHECK(c.servo[2].zero_angle_rad == doctest::Approx(c.servo[0].zero_angle_rad));
}

TEST_CASE("bad robot files are rejected with the key named") {
    auto bad = [](const char* text) -> ConfigError {
        try {
            load_robot_text(text, "robot.toml");
        } catch (const ConfigError& e) {
            return e;
        }
        FAIL("accepted: " << text);
        return ConfigError("", 0, "", "");
    };
    auto e = bad("[leg]\ncrank = 42\n");
    CHECK(e.key() == "leg.crank");
    CHECK(e.line() == 2);
    e = bad("[[servo]]\ncentre_us = 1500\n");
    CHECK(e.key() == "servo[0].channel");
    e = bad("[[servo]]\nchannel = 9\n");
    CHECK(e.key() == "servo[0].channel");
    e = bad("[[servo]]\nchannel = 1\ndirection = 0\n");
    CHECK(e.key() == "servo[0].direction");
    CHECK(e.line() == 3);
    e = bad("[[servo]]\nchannel = 1\nmin_us = 2000\nmax_us = 1000\n");
    CHECK(e.key() == "servo channel 1");
    e = bad("[path]\nstance_height_mm = 200\n");  // foot out of reach (42 + 68 = 110 mm)
    CHECK(e.key() == "path");
    CHECK(e.line() == 1);
}

TEST_CASE("robot file: the [homing] gait and budget") {
    const auto d = gl::config::load_homing_settings("", "empty.toml");
    CHECK(d.gait == "trot");
    const auto h = gl::config::load_homing_settings("[homing]\ngait = \"amble\"\nmax_time_s = 30\n", "r.toml");
    CHECK(h.gait == "amble");
    CHECK(h.max_time_s == 30);
    CHECK(h.max_energy_mj == d.max_energy_mj);
    CHECK_NOTHROW(gl::config::load_robot_text("[homing]\ngait = \"amble\"\n", "r.toml"));
    CHECK_THROWS_WITH_AS(gl::config::load_homing_settings("[homing]\ngait = \"moonwalk\"\n", "r.toml"),
                         doctest::Contains("homing.gait"), gl::config::ConfigError);
    CHECK_THROWS_WITH_AS(gl::config::load_homing_settings("[homing]\nspeed = 3\n", "r.toml"),
                         doctest::Contains("speed"), gl::config::ConfigError);
}
