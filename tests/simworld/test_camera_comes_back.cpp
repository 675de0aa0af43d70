// A camera that stops and comes back in the middle of a trial (the sim world's camera_stop
// fault) in a whole session (rig + arena keeper + fault handling, as `gaitlab train --robot sim`
// runs it, in lock-step time): the trial in progress is invalid, journaled with the frames the
// camera dropped, and retried; the session goes on to its end; no scored trial lost frames.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <utility>

#include "rig/arena_keeping.h"
#include "rig/rig.h"
#include "session/run_session.h"
#include "simworld/sim_world.h"
#include "trainer/journal.h"
#include "trainer/progress.h"
#include "trainer/session_dir.h"

using namespace gl;
namespace fs = std::filesystem;

namespace {

const char* kSession = R"(
name = "camera-comes-back"
[ga]
generations = 1
initial_gaits = ["trot", "amble", "walk"]
first_random = 0
[trial]
repeats = 2
)";

// Counts what the progress line showed.
struct Recorder : trainer::ProgressReporter {
    void trial_finished(const trainer::Progress& p, bool, double, const std::string&) override { last = p; }
    trainer::Progress last;
};

}  // namespace

TEST_CASE("a camera that stops mid-trial and comes back: the trial is invalid and retried, the session completes") {
    const fs::path dir = fs::temp_directory_path() / ("gaitlab-camera-back-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    // Stops of 0.6 s (the frames after it come with camera_gap samples for the missing ones)
    // and of 3 s (no sample for longer than the pose timeout), spread over the session so that
    // some fall inside trials.
    rig::RigSpec spec;
    spec.seed = 3;
    spec.sim_faults.camera_stop.at_s = {20, 35, 50, 65, 80, 95};
    spec.sim_faults.camera_stop_s = 0.6;
    SUBCASE("0.6 s stops") {}
    SUBCASE("3 s stops") {
        spec.sim_faults.camera_stop.at_s = {20, 28, 36, 44};
        spec.sim_faults.camera_stop_s = 3;
    }
    CAPTURE(spec.sim_faults.camera_stop_s);
    trainer::SessionDir sd = trainer::create_session_dir_from_text(dir.string(), kSession, "test");
    rig::Rig rig(spec);
    Recorder progress;
    session::SessionRunOptions ro;
    ro.write_report = false;
    ro.clock = &rig.clock();
    ro.probe = &rig.probe();
    auto keeper = rig::make_arena_keeper(rig, sd.config, sd.journal, &progress, true);
    ro.hooks = keeper.get();
    ro.rescue = &rig.assistance();
    const session::SessionRunResult res = session::run_session(sd, rig.robot(), rig.poses(), progress, ro);
    CHECK(res.summary.complete);

    const auto stats = rig.sim_world()->stats();
    REQUIRE(stats.camera_stops == spec.sim_faults.camera_stop.at_s.size());
    const auto trials = sd.journal.trials();
    int interrupted = 0, valid = 0;
    int64_t dropped = 0;
    std::map<std::pair<int, int>, int> scored;
    for (std::size_t i = 0; i < trials.size(); ++i) {
        const auto& t = trials[i];
        CAPTURE(t.reason);
        REQUIRE(t.frames_dropped >= 0);  // journaled
        REQUIRE(t.frames_late >= 0);
        dropped += t.frames_dropped;
        if (t.valid) {
            ++valid;
            ++scored[{t.label.gait, t.label.repeat}];
            CHECK(t.frames_dropped == 0);  // nothing scored lost a frame
            continue;
        }
        if (t.frames_dropped == 0) continue;
        // The camera stopped during this attempt: a camera failure, and the same repeat again.
        ++interrupted;
        const bool camera_reason =
            t.reason.rfind("camera gap", 0) == 0 || t.reason.rfind("tracking lost: no pose sample", 0) == 0;
        CHECK(camera_reason);
        REQUIRE(i + 1 < trials.size());
        CHECK(trials[i + 1].label.gait == t.label.gait);
        CHECK(trials[i + 1].label.repeat == t.label.repeat);
    }
    MESSAGE(trials.size(), " attempts, ", valid, " valid, ", interrupted, " interrupted by the camera; ", dropped,
            " frames dropped in trials");
    CHECK(interrupted >= 1);
    CHECK(valid == 6);
    CHECK(scored.size() == 6);
    for (const auto& [key, n] : scored) CHECK(n == 1);
    // The progress line carried the run's dropped frames.
    CHECK(progress.last.frames_dropped == dropped);
    // Each camera failure was journaled as a fault.
    int camera_faults = 0;
    for (const auto& e : sd.journal.events("fault"))
        camera_faults += e.detail_json.find("\"camera\"") != std::string::npos;
    CHECK(camera_faults >= interrupted);
    fs::remove_all(dir);
}
