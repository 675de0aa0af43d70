// The journal's events table and the trials' wall-clock times (docs/journal.md).
#include <doctest/doctest.h>

#include <cmath>
#include <unistd.h>
#include <filesystem>
#include <regex>
#include "trainer/journal.h"
#include "trainer/sqlite_db.h"
#include "trainer/wall_time.h"

using namespace gl::trainer;
namespace fs = std::filesystem;

namespace {

std::string scratch_journal(const std::string& name) {
    fs::path dir = fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / (name + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return (dir / "journal.sqlite").string();
}

const std::regex kIsoUtc(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");

}  // namespace

TEST_CASE("wall time: UTC, ISO 8601 with milliseconds") {
    using namespace std::chrono;
    // 2026-12-20T01:02:03.456Z is 1797728523.456 s after the epoch.
    const system_clock::time_point t{milliseconds(1797728523456LL)};
    CHECK(utc_timestamp(t) == "2026-12-20T01:02:03.456Z");
    CHECK(utc_timestamp(system_clock::time_point{milliseconds(0)}) == "1970-01-01T00:00:00.000Z");
    CHECK(std::regex_match(utc_timestamp(), kIsoUtc));
}

TEST_CASE("journal events: committed in order, read back whole and by kind") {
    const std::string path = scratch_journal("events");
    Journal j = Journal::create(path, "name = \"e\"\n", "e.toml");
    CHECK(j.events().empty());
    const int64_t a = j.commit_event({0, "", "intervention", "carried back to the start", R"({"x_mm":12.5})", 3});
    const int64_t b = j.commit_event({0, "2026-12-20T01:00:00.000Z", "pause", "battery low: 6.41 V", "", 0});
    const int64_t c = j.commit_event({0, "", "intervention", "battery swap", "{}", 0});
    CHECK(a < b);
    CHECK(b < c);

    Journal reopened = Journal::open(path);
    auto all = reopened.events();
    REQUIRE(all.size() == 3);
    CHECK(all[0].kind == "intervention");
    CHECK(all[0].reason == "carried back to the start");
    CHECK(all[0].detail_json == R"({"x_mm":12.5})");
    CHECK(all[0].trial_id == 3);
    CHECK(std::regex_match(all[0].wall_time, kIsoUtc));
    CHECK(all[1].wall_time == "2026-12-20T01:00:00.000Z");
    CHECK(all[1].detail_json == "{}");  // an empty detail is stored as an empty object
    auto carries = reopened.events("intervention");
    REQUIRE(carries.size() == 2);
    CHECK(carries[1].reason == "battery swap");
    CHECK(reopened.events("fault").empty());
    CHECK_THROWS_WITH(reopened.commit_event({0, "", "", "no kind", "{}", 0}), doctest::Contains("needs a kind"));
}

TEST_CASE("journal: a trial's wall-clock start time is kept") {
    const std::string path = scratch_journal("trial-time");
    Journal j = Journal::create(path, "name = \"t\"\n", "t.toml");
    j.commit_generation(1, {{1, 1, Operator::named, {}, "walk", Genes{}}}, "rng");
    TrialRecord r;
    r.label = {1, 1, 1, 1, 1};
    r.reason = "tracking lost";
    r.wall_time = "2026-12-20T01:02:03.456Z";
    j.commit_trial(r);
    auto trials = j.trials();
    REQUIRE(trials.size() == 1);
    CHECK(trials[0].wall_time == "2026-12-20T01:02:03.456Z");
}

TEST_CASE("journal: one written before events and trial times opens, gains both, and keeps its trials") {
    const std::string path = scratch_journal("upgrade");
    { Journal::create(path, "name = \"u\"\n", "u.toml"); }
    {
        // Take the journal back to the earlier layout: no events table, no trials.wall_time,
        // no camera columns.
        SqliteDb db(path, false);
        db.exec("DROP TABLE events");
        db.exec("ALTER TABLE trials DROP COLUMN wall_time");
        for (const char* c : {"frames_dropped", "frames_late", "latency_s"})
            db.exec((std::string("ALTER TABLE trials DROP COLUMN ") + c).c_str());
        db.exec(
            "INSERT INTO generations(generation, rng_state) VALUES(1, 'rng');"
            "INSERT INTO gaits VALUES(1, 1, 'named', '', 'walk', 1000, 0, 0.75, 0.5, 0.75, 0.25, 0.75, 0.75, 0.75,"
            " 0, 0, 30);"
            "INSERT INTO trials(gait, repeat, attempt, direction, valid, reason, non_motion, samples, "
            "invalid_samples, end_reason, telemetry, track) VALUES(1, 1, 1, 1, 0, 'old', 0, 0, 0, '', '', '')");
    }
    Journal j = Journal::open(path);
    auto trials = j.trials();
    REQUIRE(trials.size() == 1);
    CHECK(trials[0].reason == "old");
    CHECK(trials[0].wall_time.empty());
    CHECK(trials[0].frames_dropped == -1);  // not recorded then
    CHECK(trials[0].frames_late == -1);
    CHECK(std::isnan(trials[0].latency_s));
    j.commit_event({0, "", "resume", "resumed", "{}", 0});
    CHECK(j.events().size() == 1);
    // The session goes on with the camera figures in its new trials.
    TrialRecord r;
    r.label = {1, 1, 1, 2, 1};
    r.reason = "camera gap";
    r.frames_dropped = 18;
    r.frames_late = 2;
    r.latency_s = 0.125;
    j.commit_trial(r);
    trials = j.trials();
    REQUIRE(trials.size() == 2);
    CHECK(trials[1].frames_dropped == 18);
    CHECK(trials[1].frames_late == 2);
    CHECK(trials[1].latency_s == 0.125);
}

TEST_CASE("journal: a trial's camera figures are kept, an unmeasured latency as NaN") {
    const std::string path = scratch_journal("trial-camera");
    Journal j = Journal::create(path, "name = \"t\"\n", "t.toml");
    j.commit_generation(1, {{1, 1, Operator::named, {}, "walk", Genes{}}}, "rng");
    TrialRecord r;
    r.label = {1, 1, 1, 1, 1};
    r.frames_dropped = 3;
    j.commit_trial(r);
    const auto trials = j.trials();
    REQUIRE(trials.size() == 1);
    CHECK(trials[0].frames_dropped == 3);
    CHECK(trials[0].frames_late == 0);
    CHECK(std::isnan(trials[0].latency_s));
}
