#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "twin/model_builder.h"
#include "twin/twin.h"

TEST_CASE("the committed models/quadruped.xml is the generator's output for the defaults") {
    std::ifstream f(std::string(GAITLAB_SOURCE_DIR) + "/models/quadruped.xml");
    REQUIRE(f.good());
    std::stringstream ss;
    ss << f.rdbuf();
    // If this fails: build gaitlab-twin-model and run `gaitlab-twin-model > models/quadruped.xml`.
    CHECK(ss.str() == gl::twin::build_mjcf(gl::twin::TwinOptions{}));
}

TEST_CASE("the compiled model weighs what the mass budget says") {
    gl::twin::TwinOptions o;
    gl::twin::Twin twin(o);
    CHECK(twin.mass_kg() * 1000.0 == doctest::Approx(gl::twin::robot_mass_g(o)).epsilon(1e-6));
    // Paper's robot: two 100 x 80 x 4 mm Perspex halves (37.8 g each), nine servos, links.
    CHECK(twin.mass_kg() > 0.30);
    CHECK(twin.mass_kg() < 0.42);
    o.payload_g = 100;
    gl::twin::Twin loaded(o);
    CHECK(loaded.mass_kg() - twin.mass_kg() == doctest::Approx(0.100).epsilon(1e-6));
}

TEST_CASE("the leg geometry comes from the robot description") {
    gl::twin::TwinOptions o;
    o.robot.leg.distal_mm = 72.0f;
    const std::string xml = gl::twin::build_mjcf(o);
    CHECK(xml.find("fromto=\"0 0 0 0.072 0 0\"") != std::string::npos);
    CHECK(xml.find("fromto=\"0 0 0 0.068 0 0\"") == std::string::npos);
}

TEST_CASE("impossible options are rejected with the offending field named") {
    gl::twin::TwinOptions o;
    o.robot.path.stance_height_mm = 150.0f;  // beyond crank + distal = 110 mm
    CHECK_THROWS_WITH_AS(gl::twin::build_mjcf(o), doctest::Contains("stance_height_mm"), std::invalid_argument);
    gl::twin::TwinOptions p;
    p.payload_g = -5;
    CHECK_THROWS_WITH_AS(gl::twin::Twin{p}, doctest::Contains("payload_g"), std::invalid_argument);
    gl::twin::TwinOptions t;
    t.timestep_s = 0.05;
    CHECK_THROWS_WITH_AS(gl::twin::build_mjcf(t), doctest::Contains("timestep_s"), std::invalid_argument);
    gl::twin::TwinOptions c;
    c.robot.servo[3].us_per_rad = 0;
    CHECK_THROWS_WITH_AS(gl::twin::Twin{c}, doctest::Contains("robot.servo[3]"), std::invalid_argument);
}
