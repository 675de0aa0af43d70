// The sim world as a reproducible instrument: `gaitlab train --robot sim --camera sim` runs in
// lock-step virtual time, so a seed gives the same trials.csv whether the machine is quiet or
// both of its cores are busy with other work.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "run_command.h"

namespace fs = std::filesystem;
using cli_test::run;

namespace {

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// One generation of two gaits (a named and a random one), one trial each.
const char* kSmallSession =
    "[ga]\ngenerations = 1\narchive_size = 2\ninitial_gaits = [\"trot\"]\nfirst_random = 1\n"
    "[trial]\nrepeats = 1\n";

// Keeps n threads spinning until destroyed: the load of another program on the machine.
class BusyCores {
public:
    explicit BusyCores(unsigned n) {
        for (unsigned i = 0; i < n; ++i)
            threads_.emplace_back([this] {
                volatile uint64_t x = 0;
                while (!stop_.load(std::memory_order_relaxed)) x = x * 6364136223846793005ull + 1;
            });
    }
    ~BusyCores() {
        stop_.store(true);
        for (auto& t : threads_) t.join();
    }

private:
    std::atomic<bool> stop_{false};
    std::vector<std::thread> threads_;
};

// `gaitlab train ARGS` started in the background, its output to a file; SIGKILLed by kill().
class Background {
public:
    Background(std::vector<std::string> args, const fs::path& log) {
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
        args.insert(args.begin(), GAITLAB_EXE);
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (posix_spawn(&pid_, GAITLAB_EXE, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
        posix_spawn_file_actions_destroy(&fa);
    }
    ~Background() { kill(); }
    bool started() const { return pid_ > 0; }
    bool running() {
        if (pid_ <= 0) return false;
        if (::waitpid(pid_, nullptr, WNOHANG) == pid_) pid_ = -1;
        return pid_ > 0;
    }
    void kill() {
        if (pid_ <= 0) return;
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }

private:
    pid_t pid_ = -1;
};

}  // namespace

TEST_CASE("gaitlab train --robot sim: a seed gives a bit-identical trials.csv on a quiet and a loaded machine") {
    const fs::path dir = fs::temp_directory_path() / ("gaitlab-determinism-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "small.toml") << kSmallSession;
    auto train = [&](const std::string& out, const std::string& seed) {
        return run({"train", "--robot", "sim", "--camera", "sim", "--config", (dir / "small.toml").string(), "--seed",
                    seed, "--out", (dir / out).string(), "--no-report"});
    };
    const auto quiet = train("quiet", "5");
    REQUIRE_MESSAGE(quiet.code == 0, quiet.err);
    cli_test::Result loaded;
    {
        BusyCores busy(std::max(2u, std::thread::hardware_concurrency()));
        loaded = train("loaded", "5");
    }
    REQUIRE_MESSAGE(loaded.code == 0, loaded.err);
    const auto other = train("other", "6");
    REQUIRE_MESSAGE(other.code == 0, other.err);

    const std::string a = read_file(dir / "quiet" / "trials.csv");
    const std::string b = read_file(dir / "loaded" / "trials.csv");
    const std::string c = read_file(dir / "other" / "trials.csv");
    REQUIRE(std::count(a.begin(), a.end(), '\n') == 3);  // the header and two trials
    CHECK(a == b);
    CHECK(a != c);  // another seed: another world (camera noise, INA219 noise, GA draws)
    fs::remove_all(dir);
}

TEST_CASE("gaitlab train --resume: a sim session killed with SIGKILL ends with the uninterrupted run's trials.csv") {
    const fs::path dir = fs::temp_directory_path() / ("gaitlab-killresume-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "small.toml") << kSmallSession;
    auto args = [&](const std::string& out) {
        return std::vector<std::string>{
            "train",  "--robot", "sim",   "--camera",           "sim",        "--config", (dir / "small.toml").string(),
            "--seed", "7",       "--out", (dir / out).string(), "--no-report"};
    };
    const auto whole = run(args("whole"));
    REQUIRE_MESSAGE(whole.code == 0, whole.err);

    // Killed once its first trial is journaled (the progress line says so), before the second.
    {
        Background bg(args("killed"), dir / "killed.log");
        REQUIRE(bg.started());
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        bool first = false;
        while (!first && bg.running() && std::chrono::steady_clock::now() < end) {
            first = read_file(dir / "killed.log").find("trials 1/2") != std::string::npos;
            if (!first) std::this_thread::yield();
        }
        REQUIRE(first);
        bg.kill();
    }
    REQUIRE_FALSE(fs::exists(dir / "killed" / "trials.csv"));  // written at the end only
    const auto resumed = run({"train", "--resume", (dir / "killed").string(), "--no-report"});
    REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
    CHECK(resumed.out.find("replaying it from its start") != std::string::npos);
    CHECK(resumed.out.find("were reproduced exactly") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "killed" / "journal.killed.sqlite"));  // removed once reproduced
    CHECK(read_file(dir / "killed" / "trials.csv") == read_file(dir / "whole" / "trials.csv"));
    fs::remove_all(dir);
}
