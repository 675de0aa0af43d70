// The boundary guard in the trial runner, and the arena keeper's journal: interventions,
// homing walks, boundary ends (docs/journal.md), against the kinematic robot.
#include <doctest/doctest.h>
#include <unistd.h>
#include <filesystem>
#include "kinematic_robot.h"
#include "trainer/arena_keeper.h"
#include "trainer/session_runner.h"
#include "trainer/trial_runner.h"

using namespace gl::trainer;
using gl::trainer::test::KinematicRobot;
namespace fs = std::filesystem;

namespace {

std::string scratch_journal(const std::string& name) {
    fs::path dir = fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / (name + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return (dir / "journal.sqlite").string();
}

// A kinematic robot whose camera follows the trial as it runs (samples every 1/30 s of walking),
// so the trial runner sees the walk and its boundary guard can stop it.
struct WalkingRobot : KinematicRobot {
    int to_walk = 0, dir = 1;
    double phase = 0;  // fraction of a cycle walked
    bool stopped = false;
    void start_trial(int cycles, int direction) override {
        to_walk = cycles * 18;  // 18 frames per 0.6 s cycle
        dir = direction;
        stopped = false;
        ++trials;
    }
    bool next(gl::vision::PoseSample& s, double timeout) override {
        if (to_walk > 0 && !stopped) {
            pending_cycles = 1;
            pending_dir = dir;
            const double keep = stride_mm;
            stride_mm = keep / 18;
            KinematicRobot::wait_trial_done(0);
            stride_mm = keep;
            t -= 0.6;  // one frame, not one cycle
            --to_walk;
        }
        return KinematicRobot::next(s, timeout);
    }
    TrialOutcome wait_trial_done(double) override {
        gl::vision::PoseSample s;
        while (to_walk > 0 && !stopped) next(s, 0);  // a walk nobody watched (a homing leg)
        TrialOutcome o;
        o.energy_mj = 900;
        o.duration_s = 4.2;
        o.end_reason = stopped ? "stopped" : "cycles_done";
        to_walk = 0;
        return o;
    }
    void stop() noexcept override { stopped = true; }
};

// A world that logs carries: rescue() puts the robot back at the centre facing +x.
struct FakeAssistance : Assistance {
    KinematicRobot& bot;
    std::vector<Intervention> log;
    int rescues = 0;
    explicit FakeAssistance(KinematicRobot& b) : bot(b) {}
    void rescue(const std::string& reason) override {
        ++rescues;
        log.push_back({"rescue: " + reason, R"({"to":[300,200]})"});
        bot.x = 300;
        bot.y = 200;
        bot.heading = 0;
        bot.stuck = false;
    }
    std::vector<Intervention> take_interventions() override {
        std::vector<Intervention> out;
        out.swap(log);
        return out;
    }
};

// The keeper's options of the tests: the guard on, the trot as the homing gait, steering.
ArenaKeeperOptions keeper_options() {
    ArenaKeeperOptions o;
    o.guard.enabled = true;
    o.homing_gait = named_gait("trot");
    o.homing.can_steer = true;
    return o;
}

}  // namespace

TEST_CASE("boundary guard: a trial that walks towards the wall is stopped at the margin and scored pro rata") {
    WalkingRobot bot;
    bot.x = 330;  // trot: 7 cycles of 30 mm would reach x = 540, inside the margin from x = 490
    gl::config::TrialConfig tc;
    gl::config::FitnessConfig fc;
    TrialRunner runner(tc, fc, bot, bot);
    BoundaryGuard g;
    g.enabled = true;
    g.margin_mm = 110;
    runner.set_boundary(g);
    TrialRecord r = runner.run(named_gait("trot"), {1, 1, 1, 1, 1});
    CHECK(r.boundary);
    CHECK(r.end_reason == "boundary");
    CHECK(bot.stopped);
    CHECK(r.valid);
    CHECK(bot.x == doctest::Approx(490).epsilon(0.01));
    // The score of the partial walk, scaled by the fraction of the 4.2 s trial it lasted.
    const double full = fitness_score(r.metrics, r.w_mj, fc);
    CHECK(r.metrics.duration_s < 4.2 * 0.9);
    CHECK(r.score == doctest::Approx(full * r.metrics.duration_s / 4.2));

    // Away from the wall the same trial runs its 7 T.
    WalkingRobot free;
    free.x = 200;
    TrialRunner runner2(tc, fc, free, free);
    runner2.set_boundary(g);
    TrialRecord r2 = runner2.run(named_gait("trot"), {1, 1, 1, 1, 1});
    CHECK_FALSE(r2.boundary);
    CHECK(r2.end_reason == "cycles_done");
    CHECK(free.x == doctest::Approx(410).epsilon(0.01));

    // A robot that starts a little inside the margin may walk out of it.
    WalkingRobot inside;
    inside.x = 495;
    TrialRunner runner3(tc, fc, inside, inside);
    runner3.set_boundary(g);
    TrialRecord r3 = runner3.run(named_gait("trot"), {1, 1, 1, 1, -1});
    CHECK_FALSE(r3.boundary);
    CHECK(inside.x < 300);

    // Starting inside the margin of one side relaxes that side only: the robot that starts
    // 100 mm from x = 0 is stopped at the full margin of x = 600.
    const GuardLimits lim = g.limits(100, 200);
    CHECK(lim.x_lo == doctest::Approx(90));
    CHECK(lim.x_hi == doctest::Approx(490));
    CHECK(lim.y_lo == doctest::Approx(110));
    CHECK(lim.y_hi == doctest::Approx(290));
    WalkingRobot near_west;
    near_west.x = 100;
    near_west.stride_mm = 60;  // 7 cycles of 60 mm would reach x = 520
    TrialRunner runner4(tc, fc, near_west, near_west);
    runner4.set_boundary(g);
    TrialRecord r4 = runner4.run(named_gait("trot"), {1, 1, 1, 1, 1});
    CHECK(r4.boundary);
    CHECK(near_west.x == doctest::Approx(490).epsilon(0.01));
}

TEST_CASE(
    "arena keeper: homes the robot before a trial that does not fit, journals it, and counts nothing as an "
    "intervention") {
    const std::string path = scratch_journal("keeper-home");
    Journal j = Journal::create(path, "name = \"k\"\n", "k.toml");
    KinematicRobot bot;
    bot.x = 300;
    bot.y = 200;
    bot.heading = 0;
    FakeAssistance help(bot);
    const ArenaKeeperOptions o = keeper_options();
    ArenaKeeper keeper(o, bot, bot, j, help, [&](double l, double r) { bot.set_steering(l, r); });
    const int dir = keeper.before_trial(named_gait("trot"), 1, 1);
    // The heading is unknown: a probe walk. The gait has not walked: a gait probe (3 cycles)
    // from the middle, and a probe for the heading after it. Then a start spot from which 7
    // cycles of 30 mm fit in the arena less the margin.
    CHECK(keeper.counts().gait_probes == 1);
    const double travel = bot.heading + (dir < 0 ? M_PI : 0);
    CHECK(room_mm(o.guard, bot.x, bot.y, travel) >= 7 * 30 + 20);
    const auto homing = j.events("homing");
    REQUIRE(homing.size() >= 3);  // the probe (heading unknown), the gait probe, the walk
    CHECK(homing.front().detail_json.find("\"walk\":\"probe\"") != std::string::npos);
    int gait_probes = 0;
    for (const auto& e : homing) gait_probes += e.reason == "gait probe: reached";
    CHECK(gait_probes == 1);
    for (const auto& e : homing) CHECK(e.detail_json.find("\"success\":false") == std::string::npos);
    CHECK(keeper.counts().homing_walks == static_cast<int>(homing.size()));
    CHECK(keeper.counts().homing_mj > 0);
    CHECK(keeper.counts().interventions == 0);
    CHECK(j.events("intervention").empty());
    CHECK(help.rescues == 0);
}

TEST_CASE(
    "arena keeper: a gait that walks backwards under forward is probed, placed, and runs its trials clear of the walls") {
    const std::string path = scratch_journal("keeper-reversed");
    Journal j = Journal::create(path, "name = \"k\"\n", "k.toml");
    WalkingRobot bot;
    bot.x = 180;  // near the west end, facing +x: "forward" of the GA gait goes into the wall
    bot.y = 210;
    bot.reverse_others = true;
    FakeAssistance help(bot);
    const ArenaKeeperOptions o = keeper_options();
    ArenaKeeper keeper(o, bot, bot, j, help, [&](double l, double r) { bot.set_steering(l, r); });
    gl::config::TrialConfig tc;
    gl::config::FitnessConfig fc;
    TrialRunner runner(tc, fc, bot, bot);
    runner.set_boundary(keeper.boundary());
    Genes ga = named_gait("trot");
    ga[1] = 0.1;  // another gait (the robot walks it reversed)
    for (int rep = 1; rep <= 3; ++rep) {
        const int dir = keeper.before_trial(ga, 7, rep % 2 ? 1 : -1);
        TrialLabel label{1, 7, rep, 1, dir};
        TrialRecord rec = runner.run(ga, label);
        CAPTURE(rep);
        CHECK(rec.valid);
        CHECK_FALSE(rec.boundary);
        CHECK(rec.metrics.d_mm == doctest::Approx(210).epsilon(0.05));
        keeper.after_trial(rec, rep);
    }
    CHECK(keeper.counts().gait_probes == 1);
    CHECK(keeper.counts().boundary_ends == 0);
    CHECK(keeper.counts().interventions == 0);
    CHECK(help.rescues == 0);
    CHECK(j.events("boundary").empty());
}

TEST_CASE("arena keeper: a homing walk that fails asks for a rescue, journaled as an intervention") {
    const std::string path = scratch_journal("keeper-rescue");
    Journal j = Journal::create(path, "name = \"k\"\n", "k.toml");
    KinematicRobot bot;
    bot.x = 450;
    bot.stuck = true;  // fallen: the legs move, the robot does not
    FakeAssistance help(bot);
    ArenaKeeperOptions o;
    o.guard.enabled = true;
    o.homing_gait = named_gait("trot");
    ArenaKeeper keeper(o, bot, bot, j, help, [&](double l, double r) { bot.set_steering(l, r); });
    keeper.before_trial(named_gait("trot"), 1, 1);
    CHECK(help.rescues == 1);
    const auto iv = j.events("intervention");
    REQUIRE(iv.size() == 1);
    CHECK(iv[0].reason.find("rescue: the robot does not move") == 0);
    CHECK(iv[0].detail_json == R"({"to":[300,200]})");
    CHECK(keeper.counts().interventions == 1);
    // It could not walk: a fall, journaled with the gait of the trial before (none yet: 0).
    CHECK(keeper.counts().falls == 1);
    const auto falls = j.events("fall");
    REQUIRE(falls.size() == 1);
    CHECK(falls[0].detail_json == R"({"gait":0})");
    // Before asking, it stood for immobile_wait_s and was probed again.
    const auto waits = j.events("immobile");
    REQUIRE(waits.size() == 1);
    CHECK(waits[0].detail_json == R"({"wait_s":30,"freed":false})");
    CHECK(waits[0].id < falls[0].id);
    // Carries the world made on its own are journaled too, with the trial they followed.
    help.log.push_back({"experimenter: the LED was within 150 mm of the arena border", "{}"});
    TrialRecord rec;
    rec.label = {1, 1, 1, 1, 1};
    keeper.after_trial(rec, 7);
    const auto iv2 = j.events("intervention");
    REQUIRE(iv2.size() == 2);
    CHECK(iv2[1].trial_id == 7);
    CHECK(keeper.counts().interventions == 2);
}

// A servo that jams (nothing moves) and frees itself once the robot has stood for a while.
struct JammedRobot : KinematicRobot {
    double free_at_s = 0;
    void hold_start_pose(double s) override {
        KinematicRobot::hold_start_pose(s);
        if (t >= free_at_s) stuck = false;
    }
};

TEST_CASE("arena keeper: a robot that cannot walk for a while stands and walks again, nobody is asked") {
    // A jam of 20 s before the first trial, with the keeper standing immobile_wait_s before it asks.
    struct Run {
        Journal j;
        int rescues = 0;
        HookCounts counts;
        RobotPose pose;
    };
    auto run = [](const std::string& name, double immobile_wait_s) {
        Run r{Journal::create(scratch_journal(name), "name = \"k\"\n", "k.toml"), 0, {}, {}};
        JammedRobot bot;
        bot.stuck = true;
        bot.free_at_s = 20;
        FakeAssistance help(bot);
        ArenaKeeperOptions o;
        o.guard.enabled = true;
        o.homing_gait = named_gait("trot");
        o.immobile_wait_s = immobile_wait_s;
        ArenaKeeper keeper(o, bot, bot, r.j, help, [&](double l, double rr) { bot.set_steering(l, rr); });
        keeper.before_trial(named_gait("trot"), 1, 1);
        r.rescues = help.rescues;
        r.counts = keeper.counts();
        r.pose = keeper.last_pose();
        return r;
    };
    Run waited = run("keeper-jam", 30);
    CHECK(waited.rescues == 0);
    CHECK(waited.counts.falls == 0);
    CHECK(waited.j.events("fall").empty());
    CHECK(waited.j.events("intervention").empty());
    const auto waits = waited.j.events("immobile");
    REQUIRE(waits.size() == 1);
    CHECK(waits[0].detail_json == R"({"wait_s":30,"freed":true})");
    CHECK(waited.pose.heading_known);  // the probe after the wait measured it

    // Without the wait the same jam is a fall and a rescue.
    Run at_once = run("keeper-jam-nowait", 0);
    CHECK(at_once.rescues == 1);
    CHECK(at_once.counts.falls == 1);
}

TEST_CASE("no assistance: a rescue on real hardware stops the session naming what is needed") {
    NoAssistance none;
    CHECK_THROWS_AS(none.rescue("homing failed: stuck"), SessionStalled);
    try {
        none.rescue("homing failed: stuck");
    } catch (const SessionStalled& e) {
        CHECK(std::string(e.what()).find("needs a person: homing failed: stuck") != std::string::npos);
    }
    CHECK(none.take_interventions().empty());
}
