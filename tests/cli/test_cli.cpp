#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/defaults.h"
#include "core/five_bar_ik.h"
#include "emu_process.h"
#include "run_command.h"

using cli_test::run;

TEST_CASE("gaitlab ik prints theta1_deg theta2_deg as the firmware's IK computes them") {
    for (const auto& xy : {std::pair{0.0, -80.0}, {15.0, -70.0}, {-20.0, -90.0}}) {
        const double x = xy.first, y = xy.second;  // named copies: clang 14 (clang-tidy) cannot capture bindings
        CAPTURE(x);
        CAPTURE(y);
        auto r = run({"ik", "--x", std::to_string(x), "--y", std::to_string(y)});
        REQUIRE(r.code == 0);
        double t1 = 0, t2 = 0;
        REQUIRE(std::sscanf(r.out.c_str(), "%lf %lf", &t1, &t2) == 2);
        float f1, f2;
        REQUIRE(gl::five_bar_ik(gl::default_robot_config().leg, float(x), float(y), f1, f2) == gl::IkStatus::ok);
        CHECK(t1 == doctest::Approx(f1 * 180 / M_PI).epsilon(1e-4));
        CHECK(t2 == doctest::Approx(f2 * 180 / M_PI).epsilon(1e-4));
        // Knees outside: the front elbow ahead of the front motor, the rear one behind the rear motor.
        CHECK(std::cos(t1 * M_PI / 180) > 0);
        CHECK(std::cos(t2 * M_PI / 180) < 0);
    }
}

TEST_CASE("gaitlab ik refuses an unreachable target with the reason and a non-zero exit") {
    auto r = run({"ik", "--x", "0", "--y", "-150"});
    CHECK(r.code != 0);
    CHECK(r.out.empty());
    CHECK(r.err.find("out_of_reach") != std::string::npos);
    auto near = run({"ik", "--x", "0", "--y", "-1"});
    CHECK(near.code != 0);
    CHECK(!near.err.empty());
}

TEST_CASE("gaitlab ik --robot reads the geometry from a robot file and names a broken one") {
    auto dir = std::filesystem::temp_directory_path() / ("gaitlab-cli-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "bad.toml") << "[leg]\ncrank_mm = \"long\"\n";
    auto r = run({"ik", "--x", "0", "--y", "-80", "--robot", (dir / "bad.toml").string()});
    CHECK(r.code != 0);
    CHECK(r.err.find("bad.toml") != std::string::npos);
    CHECK(r.err.find("crank_mm") != std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST_CASE("gaitlab info prints the emulator's HELLO as JSON, and fails clearly on a dead port") {
    emu_test::EmuProcess emu({"--reset-cause", "watchdog"});
    REQUIRE(emu.started());
    std::string pty = emu.read_line();
    REQUIRE(!pty.empty());
    auto r = run({"info", "--port", pty});
    REQUIRE(r.code == 0);
    auto j = nlohmann::json::parse(r.out);
    CHECK(j["protocol_version"] == "1.2");
    CHECK(j["reset_cause"] == "watchdog");
    CHECK(j["boot_counter"] == 1);
    CHECK(j["calibration_defaults"] == true);

    auto bad = run({"info", "--port", "/dev/gaitlab-no-such-port"});
    CHECK(bad.code != 0);
    CHECK(bad.err.find("/dev/gaitlab-no-such-port") != std::string::npos);
}

TEST_CASE("gaitlab train --sim-fault: a bad key or value is refused before the session directory is made") {
    const std::string dir = std::string(GAITLAB_BINARY_DIR) + "/tmp_cli_sim_fault";
    std::filesystem::remove_all(dir);
    auto bad = run({"train", "--out", dir, "--sim-fault", "to_host_corrupt=2"});
    CHECK(bad.code != 0);
    CHECK(bad.err.find("--sim-fault to_host_corrupt=2") != std::string::npos);
    CHECK(bad.err.find("sim.faults.to_host_corrupt") != std::string::npos);
    auto unknown = run({"train", "--out", dir, "--sim-fault", "colour=red"});
    CHECK(unknown.code != 0);
    CHECK(unknown.err.find("sim.faults.colour") != std::string::npos);
    auto real = run({"train", "--out", dir, "--robot", "/dev/ttyACM9", "--camera", "/dev/video9", "--sim-fault",
                     "battery_mah=900"});
    CHECK(real.code != 0);
    CHECK(real.err.find("--sim-fault needs --robot sim") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("gaitlab track --start: the first lock takes the LED at the known start, not a spot elsewhere") {
    const std::string dir = std::string(GAITLAB_BINARY_DIR) + "/tmp_cli_track_start";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string arena = std::string(GAITLAB_SOURCE_DIR) + "/config/arena.toml";
    auto rows = [](const std::string& path, int& valid) {
        std::ifstream in(path);
        std::string line;
        int n = 0;
        valid = 0;
        std::getline(in, line);  // header
        while (std::getline(in, line)) {
            ++n;
            valid += line.find(",1,ok") != std::string::npos;
        }
        return n;
    };
    // The sim source's LED starts at the arena's centre (vision::demo_led_path).
    auto at = run({"track", "--camera", "sim", "--arena", arena, "--out", dir + "/at.csv", "--duration", "2", "--start",
                   "300", "200"});
    REQUIRE_MESSAGE(at.code == 0, at.err);
    int valid = 0;
    const int n = rows(dir + "/at.csv", valid);
    CHECK(n > 50);
    CHECK(valid == n);
    // Told the LED stands 250 mm from where it is, the tracker takes no spot.
    auto away = run({"track", "--camera", "sim", "--arena", arena, "--out", dir + "/away.csv", "--duration", "2",
                     "--start", "100", "100"});
    REQUIRE_MESSAGE(away.code == 0, away.err);
    CHECK(rows(dir + "/away.csv", valid) > 50);
    CHECK(valid == 0);
    auto outside = run({"track", "--camera", "sim", "--arena", arena, "--out", dir + "/x.csv", "--start", "700", "0"});
    CHECK(outside.code != 0);
    CHECK(outside.err.find("--start 700 0: outside the arena (x 0..600 mm, y 0..400 mm") != std::string::npos);
    std::filesystem::remove_all(dir);
}
