// SIGKILL at many points of a session (after k committed trials, inside a trial before its
// commit, right after a generation plan, and at random wall-clock moments), then resume: the
// final trials.csv (genes, operators, parents, every attempt with its validity, reason and
// scores) must equal that of an uninterrupted run with the same seed.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>
#include <filesystem>
#include <random>
#include <string>
#include <vector>
#include "config/session_file.h"

namespace fs = std::filesystem;

namespace {

const char* kSession = R"(
name = "kill-test"
[ga]
generations = 4
initial_gaits = ["walk", "canter", "trot"]
first_random = 2
random_per_generation = 1
mutation_per_generation = 2
pairing_per_generation = 2
archive_size = 4
seed = 77
[trial]
repeats = 2
)";

std::string scratch(const std::string& name) {
    fs::path p = fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / (name + "-" + std::to_string(getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

pid_t spawn(const std::vector<std::string>& args) {
    pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(KILLABLE_SESSION_EXE));
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        int devnull = ::open("/dev/null", 1);
        if (devnull >= 0) dup2(devnull, 1);
        execv(KILLABLE_SESSION_EXE, argv.data());
        _exit(127);
    }
    return pid;
}

int wait_status(pid_t pid) {
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    return status;
}

bool killed(int status) { return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL; }
bool done(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

struct Fixture {
    std::string session_file;
    std::string reference_csv;
    Fixture() {
        const std::string dir = scratch("kill-ref");
        session_file = dir + "/session.toml";
        std::FILE* f = std::fopen(session_file.c_str(), "w");
        std::fputs(kSession, f);
        std::fclose(f);
        REQUIRE(done(wait_status(spawn({dir + "/run", "--session", session_file}))));
        reference_csv = gl::config::read_text_file(dir + "/run/trials.csv");
    }
};

const Fixture& fixture() {
    static Fixture f;
    return f;
}

// Kills a fresh session at `kill_opt value`, resumes it to the end, returns its CSV.
std::string killed_then_resumed(const std::string& name, const std::vector<std::vector<std::string>>& kills) {
    const std::string dir = scratch(name) + "/run";
    bool first = true;
    for (const auto& k : kills) {
        std::vector<std::string> args{dir};
        if (first) args.insert(args.end(), {"--session", fixture().session_file});
        args.insert(args.end(), k.begin(), k.end());
        int st = wait_status(spawn(args));
        INFO("kill " << k[0] << " " << k[1]);
        CHECK(killed(st));
        CHECK_FALSE(fs::exists(dir + "/trials.csv"));
        first = false;
    }
    REQUIRE(done(wait_status(spawn({dir}))));  // resume: no --session, the journal has it
    return gl::config::read_text_file(dir + "/trials.csv");
}

}  // namespace

TEST_CASE("kill/resume: reference run is complete and non-trivial") {
    const std::string& csv = fixture().reference_csv;
    std::size_t rows = 0;
    for (char c : csv) rows += c == '\n';
    CHECK(rows > 1 + 20 * 2);                     // 20 gaits x 2 repeats, plus retried attempts
    CHECK(csv.find(",0,") != std::string::npos);  // some attempts were invalid and retried
    CHECK(csv.find(",pairing,") != std::string::npos);
}

TEST_CASE("kill/resume: SIGKILL after k committed trials") {
    for (int k : {1, 2, 3, 5, 8, 13, 21, 30, 40}) {
        INFO("k = " << k);
        CHECK(killed_then_resumed("after-" + std::to_string(k), {{"--kill-after-trials", std::to_string(k)}}) ==
              fixture().reference_csv);
    }
}

TEST_CASE("kill/resume: SIGKILL inside a trial, before its commit") {
    for (int k : {1, 2, 4, 9, 17, 26, 38}) {
        INFO("k = " << k);
        CHECK(killed_then_resumed("mid-" + std::to_string(k), {{"--kill-mid-trial", std::to_string(k)}}) ==
              fixture().reference_csv);
    }
}

TEST_CASE("kill/resume: SIGKILL right after a generation plan was committed") {
    for (int g : {1, 2, 3, 4}) {
        INFO("generation " << g);
        CHECK(killed_then_resumed("plan-" + std::to_string(g), {{"--kill-after-plan", std::to_string(g)}}) ==
              fixture().reference_csv);
    }
}

TEST_CASE("kill/resume: killed again and again while resuming") {
    CHECK(killed_then_resumed("chain", {{"--kill-after-trials", "3"},
                                        {"--kill-mid-trial", "2"},
                                        {"--kill-after-plan", "3"},
                                        {"--kill-after-trials", "1"},
                                        {"--kill-mid-trial", "5"}}) == fixture().reference_csv);
}

TEST_CASE("kill/resume: SIGKILL from outside at random moments") {
    std::mt19937 rng(2024);
    for (int round = 0; round < 5; ++round) {
        const std::string dir = scratch("random-" + std::to_string(round)) + "/run";
        int kills = 0;
        while (true) {
            // --session is only read while no journal exists (a kill may strike before it does).
            std::vector<std::string> args{dir, "--session", fixture().session_file};
            pid_t pid = spawn(args);
            // The window widens with every kill so a slow, loaded machine still makes progress.
            usleep(std::uniform_int_distribution<int>(1000, 12000 + 500 * kills)(rng));
            ::kill(pid, SIGKILL);
            int st = wait_status(pid);
            if (done(st)) break;
            REQUIRE(killed(st));
            ++kills;
            REQUIRE(kills < 500);
        }
        INFO("round " << round << ", " << kills << " kills");
        CHECK(kills > 2);
        CHECK(gl::config::read_text_file(dir + "/trials.csv") == fixture().reference_csv);
    }
}
