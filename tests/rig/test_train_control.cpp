// The operator's hold on a running `gaitlab train` in the sim world, through the gaitlab
// program: pause, resume-paused and stop act on it through its directory, status.json follows,
// every step is journaled, and `train --resume DIR` alone restores the rig it ran with and
// reports a robot file that changed since.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "run_command.h"
#include "trainer/journal.h"

using cli_test::run;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// gaitlab as a background process, its output in a file.
struct Background {
    pid_t pid = -1;
    Background(std::vector<std::string> args, const std::string& log) {
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
        args.insert(args.begin(), GAITLAB_EXE);
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (posix_spawn(&pid, GAITLAB_EXE, &fa, nullptr, argv.data(), environ) != 0) pid = -1;
        posix_spawn_file_actions_destroy(&fa);
    }
    int wait() {
        int status = 0;
        ::waitpid(pid, &status, 0);
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    ~Background() {
        if (pid > 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
    }
};

std::string read_file(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Waits for another process to write `state` into DIR/status.json (wall clock: it is another
// process; the deadline only bounds a failure).
bool status_becomes(const fs::path& dir, const std::string& state,
                    std::chrono::seconds limit = std::chrono::seconds(120)) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
        std::ifstream in(dir / "status.json");
        json j = json::parse(in, nullptr, false);
        if (!j.is_discarded() && j.value("state", std::string()) == state) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

const char* kSmall = R"(
name = "control"
[ga]
generations = 2
initial_gaits = ["walk", "trot", "gallop", "amble"]
first_random = 0
random_per_generation = 2
mutation_per_generation = 1
pairing_per_generation = 1
[trial]
repeats = 1
)";

}  // namespace

TEST_CASE("train: gaitlab pause / resume-paused / stop act on the running session, --resume DIR restores its rig") {
    fs::path dir = fs::temp_directory_path() / ("gaitlab-rig-control-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path session = dir / "small.toml", robot = dir / "robot.toml", out = dir / "s";
    std::ofstream(session) << kSmall;
    fs::copy_file(fs::path(GAITLAB_SOURCE_DIR) / "config" / "robot.toml", robot);

    CHECK(run({"pause", out.string()}).code == 1);  // nothing there yet
    Background train({"train", "--config", session.string(), "--out", out.string(), "--robot", "sim", "--camera", "sim",
                      "--robot-file", robot.string(), "--payload-g", "20", "--no-report"},
                     (dir / "train.log").string());
    REQUIRE(train.pid > 0);
    REQUIRE(status_becomes(out, "running"));

    auto p = run({"pause", out.string()});
    INFO(read_file(dir / "train.log"));
    CHECK(p.code == 0);
    CHECK(p.out.find("paused since") == 0);
    CHECK(p.out.find("(operator: paused by the operator") != std::string::npos);
    json st = json::parse(read_file(out / "status.json"));
    CHECK(st["state"] == "paused");
    CHECK(st["pause"]["condition"] == "operator");
    auto again = run({"resume-paused", out.string()});
    CHECK(again.code == 0);
    CHECK(again.out.find("running since") == 0);
    CHECK(run({"resume-paused", out.string()}).code == 1);  // not paused any more

    // Paused again, then stopped while it waits (a running session would end too quickly to race).
    REQUIRE(run({"pause", out.string()}).code == 0);
    auto s = run({"stop", out.string()});
    CHECK(s.code == 0);
    CHECK(s.out.find("stopped since") == 0);
    CHECK(train.wait() == 3);  // stopped, resumable
    const std::string log = read_file(dir / "train.log");
    CHECK(log.find("PAUSED (operator)") != std::string::npos);
    CHECK(log.find("RESUMED (operator): resumed by the operator") != std::string::npos);

    {
        auto j = gl::trainer::Journal::open((out / "journal.sqlite").string());
        auto pauses = j.events("pause");
        REQUIRE(pauses.size() == 2);
        CHECK(json::parse(pauses[0].detail_json)["servos_released"] == true);
        CHECK(j.events("resume").size() == 1);
        auto ends = j.events("session_end");
        REQUIRE(ends.size() == 1);
        CHECK(json::parse(ends[0].detail_json)["state"] == "stopped");
        auto starts = j.events("session_start");
        REQUIRE(starts.size() == 1);
        json setup = json::parse(starts[0].detail_json);
        CHECK(setup["robot"] == "sim");
        CHECK(setup["payload_g"] == 20);
        CHECK(setup["robot_file"]["path"] == fs::absolute(robot).string());
        CHECK(setup["robot_file"]["crc32"].get<std::string>().size() == 8);
        CHECK(setup["board"]["robot_id"].get<int>() >= 0);
        CHECK(setup["board"]["reset_cause"] == "power_on");
    }

    // The robot file changes; the resume needs no other argument and says so.
    std::ofstream(robot, std::ios::app) << "\n# edited\n";
    auto r = run({"train", "--resume", out.string(), "--no-report"});
    INFO(r.out);
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(r.out.find("warning: robot file " + fs::absolute(robot).string() + " changed since the session started") !=
          std::string::npos);
    auto j = gl::trainer::Journal::open((out / "journal.sqlite").string());
    auto starts = j.events("session_start");
    REQUIRE(starts.size() == 2);
    json setup = json::parse(starts[1].detail_json);
    CHECK(setup["payload_g"] == 20);  // restored from the journal
    CHECK(setup["robot_file"]["path"] == fs::absolute(robot).string());
    CHECK(starts[1].reason == "resumed");
    CHECK(j.events("setup_changed").size() == 1);
    auto ends = j.events("session_end");
    REQUIRE(ends.size() == 2);
    CHECK(json::parse(ends[1].detail_json)["state"] == "complete");
    int valid = 0;
    for (const auto& t : j.trials()) valid += t.valid;
    CHECK(valid == 8);
    fs::remove_all(dir);
}
