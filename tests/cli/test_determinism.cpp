// The sim world as a reproducible instrument: `gaitlab train --robot sim --camera sim` runs in
// lock-step virtual time, so a seed gives the same trials.csv whether the machine is quiet or
// both of its cores are busy with other work.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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
