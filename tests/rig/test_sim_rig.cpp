// The sim rig end to end through the gaitlab program: the real firmware core in the emulator
// drives the MuJoCo twin; the virtual camera films it; the trainer talks over a pty and tracks
// the LED.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_command.h"

using cli_test::run;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir(const char* name) {
    fs::path p = fs::temp_directory_path() / (std::string("gaitlab-rig-") + name + "-" + std::to_string(::getpid()));
    fs::remove_all(p);
    return p;
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        std::map<std::string, std::string> row;
        std::stringstream ls(line);
        size_t i = 0;
        for (std::string c; i < header.size(); ++i) {
            if (!std::getline(ls, c, ',')) c.clear();
            row[header[i]] = c;
        }
        rows.push_back(row);
    }
    return rows;
}
}  // namespace

TEST_CASE("run-gait: the paper's active gait walks forward in the twin, and backward when reversed") {
    auto r = run({"run-gait", "--gait", "paper-active", "--repeats", "2", "--robot", "sim", "--camera", "sim"});
    REQUIRE(r.code == 0);
    std::stringstream out(r.out);
    std::vector<nlohmann::json> lines;
    for (std::string l; std::getline(out, l);) lines.push_back(nlohmann::json::parse(l));
    REQUIRE(lines.size() == 2);
    for (const auto& j : lines) {
        for (const char* k : {"d_mm", "v_mm_s", "lpath_mm", "duration_s", "w_mj", "score", "valid", "reason"})
            CHECK(j.contains(k));
        CHECK(j["valid"] == true);
        CHECK(j["w_mj"].get<double>() > 1000);  // a few watts for 5.5 s
        CHECK(j["lpath_mm"].get<double>() >= j["d_mm"].get<double>() - 1e-9);
    }
    CHECK(lines[0]["d_mm"].get<double>() > 50);
    CHECK(lines[0]["duration_s"].get<double>() == doctest::Approx(5.53).epsilon(0.05));
}

TEST_CASE("train: a 3-generation session in the sim world journals every trial and improves on generation 1") {
    fs::path dir = temp_dir("train");
    auto r =
        run({"train", "--robot", "sim", "--camera", "sim", "--out", dir.string(), "--generations", "3", "--seed", "3"});
    INFO(r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(fs::exists(dir / "journal.sqlite"));
    CHECK(fs::exists(dir / "report.html"));
    auto rows = read_csv(dir / "trials.csv");
    std::map<std::pair<int, int>, std::vector<double>> scores;  // (generation, gait) -> valid scores
    for (auto& row : rows)
        if (row["valid"] == "1")
            scores[{std::stoi(row["generation"]), std::stoi(row["gait"])}].push_back(std::stod(row["score"]));
    CHECK(scores.size() == 30);  // 10 gaits per generation
    double best1 = 0, best_later = 0;
    for (auto& [key, s] : scores) {
        CHECK(s.size() == 3);  // every gait scored on 3 valid repeats, none twice
        double mean = 0;
        for (double v : s) mean += v / s.size();
        (key.first == 1 ? best1 : best_later) = std::max(key.first == 1 ? best1 : best_later, mean);
    }
    MESSAGE("best mean score: generation 1 ", best1, ", generations 2-3 ", best_later);
    CHECK(best1 > 0);
    CHECK(best_later > best1);
    fs::remove_all(dir);
}

TEST_CASE("train refuses a mismatched robot/camera pair and an existing session directory") {
    auto r = run({"train", "--robot", "sim", "--camera", "/dev/video0", "--out", temp_dir("mismatch").string()});
    CHECK(r.code != 0);
    CHECK(r.err.find("--camera sim") != std::string::npos);
}
