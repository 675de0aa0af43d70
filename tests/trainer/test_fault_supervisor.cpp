// Faults pause the session, never score and never end it (fault_supervisor.h, docs/faults.md):
// the SessionRunner with a FaultSupervisor over a scripted rig, in simulated time.
#include <doctest/doctest.h>
#include <unistd.h>
#include <filesystem>
#include <nlohmann/json.hpp>
#include "config/session_file.h"
#include "scripted_rig.h"
#include "trainer/assistance.h"
#include "trainer/session_runner.h"

using namespace gl::trainer;
using namespace gl::trainer::test;
namespace fs = std::filesystem;

namespace {

// Four named gaits x 2 repeats = 8 scored trials.
const char* kSession = R"(
name = "faults"
[ga]
generations = 1
initial_gaits = ["walk", "trot", "gallop", "amble"]
first_random = 0
[trial]
repeats = 2
[faults]
auto_retry_s = 600
)";

struct Harness {
    FakeClock clock;
    ScriptedRig rig{clock};
    RecordingObserver observer;
    ProgressReporter quiet;
    std::string dir;
    std::optional<Journal> journal;
    gl::config::SessionConfig cfg;
    OperatorControl* control = nullptr;

    explicit Harness(const std::string& name, const std::string& extra = "") {
        dir = (fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / (name + "-" + std::to_string(getpid()))).string();
        fs::remove_all(dir);
        fs::create_directories(dir);
        journal.emplace(Journal::create(dir + "/journal.sqlite", std::string(kSession) + extra, "faults.toml"));
        cfg = gl::config::load_session_text(journal->session_text(), "faults.toml");
    }
    SessionSummary run() {
        SupervisorParts parts;
        parts.clock = &clock;
        parts.probe = &rig;
        parts.control = control;
        parts.observer = &observer;
        FaultSupervisor sup(cfg, *journal, rig, parts);
        SessionRunner runner(cfg, rig, rig, *journal, quiet);
        runner.set_supervisor(&sup);
        SessionSummary s = runner.run();
        sup.finished(s.complete ? "complete" : "stopped", "");
        return s;
    }
    std::vector<JournalEvent> events(const std::string& kind) const { return journal->events(kind); }
    int scored() const {
        int n = 0;
        for (const auto& t : journal->trials()) n += t.valid;
        return n;
    }
};

nlohmann::json detail(const JournalEvent& e) { return nlohmann::json::parse(e.detail_json); }

}  // namespace

TEST_CASE("faults: a clean session never pauses and scores every repeat once") {
    Harness h("clean");
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    CHECK(h.journal->trials().size() == 8);
    CHECK(h.events("pause").empty());
    CHECK(h.events("fault").empty());
    CHECK(h.rig.releases == 1);  // at the end only
    CHECK(h.observer.statuses.back().state == "complete");
}

TEST_CASE("faults: the firmware's low-battery end pauses with the servos released until a fresh battery reads high") {
    Harness h("lowbatt");
    h.rig.script[3] = Act::low_battery;
    h.rig.world.bus_mv = 4750;  // above the 4500 mV host limit: only the firmware sees it under load
    // A person swaps the battery 5 minutes after the pause began.
    double paused_at = -1;
    int attempts_at_pause = -1;
    h.clock.on_time = [&](double t) {
        if (paused_at < 0 && !h.observer.statuses.empty() && h.observer.statuses.back().state == "paused") {
            paused_at = t;
            attempts_at_pause = h.rig.attempts;
        }
        if (paused_at >= 0 && t > paused_at + 300) h.rig.world.bus_mv = 5300;
    };
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    auto trials = h.journal->trials();
    REQUIRE(trials.size() == 9);
    CHECK_FALSE(trials[2].valid);
    CHECK(trials[2].end_reason == "low_battery");
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 1);
    CHECK(faults[0].trial_id == trials[2].id);
    CHECK(detail(faults[0])["fault"] == "battery");
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "battery");
    CHECK(detail(pauses[0])["servos_released"] == true);
    auto resumes = h.events("resume");
    REQUIRE(resumes.size() == 1);
    CHECK(detail(resumes[0])["how"] == "cleared");
    // 300 s until the swap, then battery_recover_s (10 s) of good readings, checked every 2 s.
    const double paused_s = detail(resumes[0])["paused_s"];
    CHECK(paused_s >= 310);
    CHECK(paused_s <= 314);
    CHECK(h.rig.releases == 2);  // the pause, the end
    // No trial started while it was paused: the fourth attempt began after the resume.
    CHECK(h.rig.started_at_attempt.size() == 9);
    CHECK(attempts_at_pause == 3);
}

TEST_CASE("faults: the bus-voltage trend pauses before the trial the firmware would cut off") {
    Harness h("trend");
    h.rig.world.bus_mv = 5000;
    h.rig.world.sag_mv = 400;
    h.rig.world.drain_mv_per_trial = 60;  // under load: 4600, 4540, 4480 ... the cut-off is 4300
    bool swapped = false;
    int attempts_at_pause = -1;
    h.clock.on_time = [&](double) {
        if (!swapped && !h.observer.statuses.empty() && h.observer.statuses.back().state == "paused") {
            attempts_at_pause = h.rig.attempts;
            h.rig.world.bus_mv = 5400;
            h.rig.world.drain_mv_per_trial = 0;
            swapped = true;
        }
    };
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    for (const auto& t : h.journal->trials()) {
        CHECK(t.end_reason != "low_battery");
        CHECK(t.valid);  // the pause came before any trial could fail
    }
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 1);
    CHECK(faults[0].trial_id == 0);  // found before a trial
    CHECK(faults[0].reason.find("battery running out") == 0);
    const double predicted = detail(faults[0])["predicted_min_mv"];
    CHECK(predicted < 4400);  // cut-off 4300 + 100 mV margin
    CHECK(predicted > 4300);
    // 5000 - 400 - 60 k < 4400 from k = 4: four trials ran on the old battery.
    CHECK(h.events("pause").size() == 1);
    CHECK(attempts_at_pause == 4);
}

TEST_CASE("faults: a camera that stops is reopened with back-off and the session goes on") {
    Harness h("camera");
    // The camera dies during the fourth trial and can be reopened from t = 200 s after that.
    double died_at = -1;
    h.clock.on_time = [&](double t) {
        if (died_at < 0 && h.rig.attempts == 4) {
            died_at = t;
            h.rig.world.camera_alive = false;
            h.rig.world.camera_plugged = false;
        }
        if (died_at >= 0 && t > died_at + 200) h.rig.world.camera_plugged = true;
    };
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 1);
    CHECK(detail(faults[0])["fault"] == "camera");
    CHECK(faults[0].reason.find("tracking lost: no pose sample") == 0);
    auto trials = h.journal->trials();
    REQUIRE(trials.size() == 9);
    CHECK_FALSE(trials[3].valid);  // the interrupted trial is not scored
    // Back-off: 1, 2, 4, 8, 16, 32, 60, 60 ... s between reopen attempts.
    REQUIRE(h.rig.reopen_times.size() >= 7);
    for (std::size_t i = 1; i < 6; ++i) {
        const double gap = h.rig.reopen_times[i] - h.rig.reopen_times[i - 1];
        CHECK(gap == doctest::Approx(std::pow(2.0, static_cast<double>(i))).epsilon(0.01));
    }
    CHECK(h.rig.reopen_times.back() > died_at + 200);
    CHECK(h.rig.reopen_times.back() < died_at + 200 + 61);
    CHECK(h.events("resume").size() == 1);
}

TEST_CASE("faults: a board that comes back under another port is found and the trial retried") {
    Harness h("board");
    h.rig.script[2] = Act::link_lost;
    h.rig.world.board_present = false;
    h.rig.world.port_after_reconnect = "/dev/ttyACM1";
    double lost_at = -1;
    h.clock.on_time = [&](double t) {
        if (lost_at < 0 && !h.rig.world.connected) lost_at = t;
        if (lost_at >= 0 && t > lost_at + 30) h.rig.world.board_present = true;
    };
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 1);
    CHECK(detail(faults[0])["fault"] == "link");
    CHECK(detail(faults[0])["pause"] == "board");
    auto resumes = h.events("resume");
    REQUIRE(resumes.size() == 1);
    CHECK(resumes[0].reason.find("/dev/ttyACM1 (new port)") != std::string::npos);
    // Checked with back-off while it was gone, found within one back-off step after it came back.
    CHECK(h.rig.board_check_times.size() >= 5);
    CHECK(h.rig.world.port == "/dev/ttyACM1");
}

TEST_CASE("faults: a brown-out reset is journaled with its cause and pauses for the battery") {
    Harness h("brownout");
    h.rig.script[5] = Act::board_reset;
    h.rig.world.bus_mv = 4750;  // recovers only with a fresh battery
    bool swapped = false;
    h.clock.on_time = [&](double) {
        if (h.rig.attempts == 5) h.rig.world.reset_cause = "brown_out";
        if (!swapped && !h.observer.statuses.empty() && h.observer.statuses.back().state == "paused") {
            h.rig.world.bus_mv = 5200;
            swapped = true;
        }
    };
    SessionSummary s = h.run();
    CHECK(s.complete);
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 1);
    CHECK(detail(faults[0])["fault"] == "board_reset");
    CHECK(detail(faults[0])["board"]["reset_cause"] == "brown_out");
    CHECK(faults[0].reason.find("reset cause brown_out") != std::string::npos);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "battery");
}

TEST_CASE("faults: a reset between trials is journaled, and a brown-out between trials pauses for the battery") {
    Harness h("reset-between");
    h.rig.world.bus_mv = 4750;
    bool swapped = false;
    h.clock.on_time = [&](double) {
        // Both resets come after a trial ended, before the next one starts.
        if (h.rig.attempts == 2 && h.rig.world.resets == 0) {
            h.rig.world.resets = 1;
            h.rig.world.reset_cause = "watchdog";
        }
        if (h.rig.attempts == 5 && h.rig.world.resets == 1) {
            h.rig.world.resets = 2;
            h.rig.world.reset_cause = "brown_out";
        }
        if (!swapped && h.observer.statuses.back().state == "paused") {
            h.rig.world.bus_mv = 5200;
            swapped = true;
        }
    };
    CHECK(h.run().complete);
    CHECK(h.scored() == 8);
    CHECK(h.journal->trials().size() == 8);  // no trial was spoiled
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 2);
    CHECK(faults[0].reason == "board reset between trials (reset cause watchdog)");
    CHECK(faults[1].reason == "board reset between trials (reset cause brown_out): the supply sagged");
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "battery");
}

TEST_CASE("faults: a board reset for another reason is retried without a pause") {
    Harness h("reset");
    h.rig.script[5] = Act::board_reset;
    h.rig.world.reset_cause = "watchdog";
    CHECK(h.run().complete);
    CHECK(h.events("fault").size() == 1);
    CHECK(h.events("pause").empty());
    CHECK(h.scored() == 8);
}

TEST_CASE("faults: non-motion of three gaits in a row is a fallen robot, not three bad gaits") {
    Harness h("stuck");
    // Repeats 1-2 of walk stand still (one bad gait: scored), then trot and gallop too.
    for (int a : {1, 2, 3, 4, 5}) h.rig.script[a] = Act::still;
    SessionSummary s = h.run();
    CHECK(s.complete);
    auto trials = h.journal->trials();
    // walk x2 and trot's first repeat are scored non-motion ends; trot's second still counts
    // trot only once; gallop's first (attempt 5) is the third gait: invalid, and a pause.
    REQUIRE(trials.size() == 9);
    for (int i : {0, 1, 2, 3}) {
        CHECK(trials[i].non_motion);
        CHECK(trials[i].valid);
    }
    CHECK(trials[4].non_motion);
    CHECK_FALSE(trials[4].valid);
    CHECK(trials[4].reason.find("stuck or fallen: non-motion ends of 3 gaits in a row") == 0);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "fallen");
    auto resumes = h.events("resume");
    REQUIRE(resumes.size() == 1);
    CHECK(double(detail(resumes[0])["paused_s"]) == doctest::Approx(600).epsilon(0.01));
    CHECK(trials[5].valid);
    CHECK(trials[5].label.gait == trials[4].label.gait);
}

TEST_CASE("faults: the LED lost twice in a row pauses, once is a retried measurement") {
    Harness h("ledlost");
    h.rig.script[2] = Act::led_lost;  // once
    h.rig.script[5] = Act::led_lost;  // twice in a row
    h.rig.script[6] = Act::led_lost;
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    auto faults = h.events("fault");
    REQUIRE(faults.size() == 3);
    CHECK(detail(faults[0])["in_a_row"] == 1);
    CHECK(detail(faults[2])["in_a_row"] == 2);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "fallen");
    CHECK(pauses[0].reason.find("LED lost in 2 trials in a row") != std::string::npos);
}

TEST_CASE("faults: over-current is never scored, twice in a row pauses for a jammed servo") {
    Harness h("overcurrent");
    h.rig.script[3] = Act::over_current;
    h.rig.script[4] = Act::over_current;
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    auto trials = h.journal->trials();
    CHECK_FALSE(trials[2].valid);
    CHECK_FALSE(trials[3].valid);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "jammed");
}

TEST_CASE("faults: a repeat that keeps failing pauses instead of ending the session") {
    Harness h("stalled");
    for (int a = 2; a <= 7; ++a) h.rig.script[a] = Act::bad_energy;  // 6 failures of one repeat
    SessionSummary s = h.run();
    CHECK(s.complete);
    CHECK(h.scored() == 8);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "repeated_failures");
    CHECK(pauses[0].reason.find("4 invalid attempts in a row") != std::string::npos);
}

namespace {
struct ScriptedControl : OperatorControl {
    std::map<int, OperatorRequest> at_poll;  // by poll number
    std::function<OperatorRequest()> fn;
    int polls = 0;
    OperatorRequest poll() override {
        ++polls;
        if (fn) return fn();
        auto it = at_poll.find(polls);
        return it == at_poll.end() ? OperatorRequest::none : it->second;
    }
};
}  // namespace

TEST_CASE("faults: the operator pauses, the session waits (servos released) until resumed") {
    Harness h("operator");
    ScriptedControl ctl;
    double paused_at = -1;
    ctl.fn = [&] {
        if (ctl.polls == 3) return OperatorRequest::pause;
        if (paused_at < 0 && h.observer.statuses.back().state == "paused") paused_at = h.clock.t;
        if (paused_at >= 0 && h.clock.t > paused_at + 3600) return OperatorRequest::resume;
        return OperatorRequest::none;
    };
    h.control = &ctl;
    SessionSummary s = h.run();
    CHECK(s.complete);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "operator");
    auto resumes = h.events("resume");
    REQUIRE(resumes.size() == 1);
    CHECK(detail(resumes[0])["how"] == "operator");
    CHECK(double(detail(resumes[0])["paused_s"]) == doctest::Approx(3601).epsilon(0.001));
    CHECK(h.rig.releases == 2);
    // While paused, the status said so and why.
    bool seen = false;
    for (const auto& st : h.observer.statuses)
        if (st.state == "paused") {
            seen = true;
            CHECK(st.pause_condition == "operator");
            CHECK(st.pause_reason == "paused by the operator");
        }
    CHECK(seen);
}

TEST_CASE("faults: only the operator stops a paused session, it resumes later where it stopped") {
    Harness h("stop");
    h.rig.world.bus_mv = 4400;  // low from the start: paused before the first trial
    ScriptedControl ctl;
    ctl.fn = [&] { return h.clock.t > 7200 ? OperatorRequest::stop : OperatorRequest::none; };
    h.control = &ctl;
    SessionSummary s = h.run();
    CHECK_FALSE(s.complete);
    CHECK(h.journal->trials().empty());
    CHECK(h.events("pause").size() == 1);
    CHECK(h.observer.statuses.back().state == "stopped");
    CHECK(h.clock.t > 7200);
    // A fresh battery and a resumed run finish it.
    h.rig.world.bus_mv = 5200;
    h.control = nullptr;
    CHECK(h.run().complete);
    CHECK(h.scored() == 8);
}

TEST_CASE(
    "faults: a rescue pauses the session; on hardware until the operator resumes, in the sim the carry is at once") {
    Harness h("rescue");
    ScriptedControl ctl;
    const double t0 = h.clock.t;
    // The operator comes after 5 minutes (before the session's auto_retry_s of 600 s).
    ctl.fn = [&] { return h.clock.t > t0 + 300 ? OperatorRequest::resume : OperatorRequest::none; };
    SupervisorParts parts;
    parts.clock = &h.clock;
    parts.probe = &h.rig;
    parts.control = &ctl;
    parts.observer = &h.observer;
    FaultSupervisor sup(h.cfg, *h.journal, h.rig, parts);
    auto pause = [&](const std::string& reason, const std::function<void()>& carry) {
        return sup.person_needed(reason, carry);
    };

    // Real hardware: nobody carries; the session waits for the operator, who put it back.
    NoAssistance nobody;
    PausingAssistance hw(nobody, false);
    CHECK_THROWS_AS(hw.rescue("fallen"), SessionStalled);  // no supervisor yet: as before
    hw.set_pause(pause);
    hw.rescue("the robot does not move (probe walks both ways)");
    CHECK(h.clock.t > t0 + 300);
    CHECK(h.clock.t < t0 + 600);
    auto pauses = h.events("pause");
    REQUIRE(pauses.size() == 1);
    CHECK(detail(pauses[0])["condition"] == "fallen");
    CHECK(pauses[0].reason == "the robot needs a person: the robot does not move (probe walks both ways)");
    auto resumes = h.events("resume");
    REQUIRE(resumes.size() == 1);
    CHECK(detail(resumes[0])["how"] == "operator");
    CHECK(h.rig.releases == 1);  // servos released for the pause
    auto carried = hw.take_interventions();
    REQUIRE(carried.size() == 1);
    CHECK(carried[0].reason == "rescue by a person: the robot does not move (probe walks both ways)");
    CHECK(hw.take_interventions().empty());

    // The sim world: the pause is announced, its experimenter carries, the session goes on.
    struct Carrier : Assistance {
        int carries = 0;
        void rescue(const std::string& r) override {
            ++carries;
            log.push_back({"rescue: " + r, "{}"});
        }
        std::vector<Intervention> take_interventions() override {
            auto out = log;
            log.clear();
            return out;
        }
        std::vector<Intervention> log;
    } sim;
    PausingAssistance in_sim(sim, true);
    in_sim.set_pause(pause);
    const double t1 = h.clock.t;
    in_sim.rescue("homing failed: stuck");
    CHECK(sim.carries == 1);
    CHECK(h.clock.t == t1);  // no waiting
    REQUIRE(h.events("pause").size() == 2);
    REQUIRE(h.events("resume").size() == 2);
    CHECK(h.events("resume")[1].reason == "carried back by the sim world's experimenter");
    auto sim_carried = in_sim.take_interventions();
    REQUIRE(sim_carried.size() == 1);
    CHECK(sim_carried[0].reason == "rescue: homing failed: stuck");
}
