// gaitlab train in the sim world with the twin's faults injected (docs/simworld.md "Faults"):
// a board replugged under another pty, a camera that fails until reopened, a watchdog reset, a
// battery that runs low. Each one is journaled as a fault, the session pauses where the
// condition needs it and goes on by itself, no interrupted trial is scored, and the session
// completes (docs/faults.md).
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "run_command.h"
#include "trainer/journal.h"

using cli_test::run;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const char* kSession = R"(
name = "sim-faults"
[ga]
generations = 1
initial_gaits = ["walk", "trot", "gallop", "amble", "canter", "rack"]
first_random = 0
[trial]
repeats = 2
)";
}  // namespace

// The session runs in lock-step virtual time (the link client's timeouts are the world's), so
// the faults fall on the same moments of the session however loaded the machine is.
TEST_CASE("train: the twin's replug, camera loss, reset and low battery pause and resume, nothing spoiled is scored") {
    fs::path dir = fs::temp_directory_path() / ("gaitlab-rig-simfaults-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "s.toml") << kSession;
    const fs::path out = dir / "s";
    // A 2000 mAh pack at 50 % is near the charge where the gallop's sag trips the firmware.
    auto r = run({"train", "--config", (dir / "s.toml").string(), "--out", out.string(), "--no-report", "--sim-fault",
                  "replug_at=[15]", "--sim-fault", "camera_gone_at=[40]", "--sim-fault", "camera_gone_s=6",
                  "--sim-fault", "reset_at=[70]", "--sim-fault", "battery_mah=2000", "--sim-fault", "battery_soc=0.5"});
    INFO(r.out.substr(r.out.size() > 4000 ? r.out.size() - 4000 : 0));
    INFO(r.err);
    REQUIRE(r.code == 0);

    auto j = gl::trainer::Journal::open((out / "journal.sqlite").string());
    std::map<std::string, int> faults, pauses, resumes;
    for (const auto& e : j.events("fault")) faults[json::parse(e.detail_json)["fault"]]++;
    for (const auto& e : j.events("pause")) pauses[json::parse(e.detail_json)["condition"]]++;
    for (const auto& e : j.events("resume")) resumes[json::parse(e.detail_json)["condition"]]++;
    CHECK(faults["link"] >= 1);    // the replug
    CHECK(faults["camera"] >= 1);  // the capture failed
    CHECK(faults["board_reset"] == 1);
    CHECK(faults["battery"] >= 1);
    CHECK(pauses["board"] >= 1);
    CHECK(pauses["camera"] >= 1);
    CHECK(pauses["battery"] >= 1);
    CHECK(pauses == resumes);  // every pause ended by itself
    // The board was found again under its new pty, by its USB serial number.
    bool new_port = false;
    for (const auto& e : j.events("resume")) new_port = new_port || e.reason.find("(new port)") != std::string::npos;
    CHECK(new_port);
    // The reset's cause is journaled.
    for (const auto& e : j.events("fault"))
        if (json::parse(e.detail_json)["fault"] == "board_reset")
            CHECK(json::parse(e.detail_json)["board"]["reset_cause"] == "watchdog");
    // The sim world's operator swapped the battery once per battery pause, journaled as an
    // intervention (the session's other interventions are rescues of a robot with no room).
    int swaps = 0;
    for (const auto& e : j.events("intervention"))
        swaps += json::parse(e.detail_json).value("what", "") == "battery_swap";
    CHECK(swaps == pauses["battery"]);
    // Nothing a fault interrupted was scored; every repeat was, once.
    int valid = 0;
    for (const auto& t : j.trials()) {
        if (!t.valid) continue;
        ++valid;
        CHECK(t.end_reason != "low_battery");
        CHECK(t.end_reason != "over_current");
    }
    CHECK(valid == 12);
    auto ends = j.events("session_end");
    REQUIRE(ends.size() == 1);
    CHECK(json::parse(ends[0].detail_json)["state"] == "complete");
    fs::remove_all(dir);
}
