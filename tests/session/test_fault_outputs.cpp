// What the operator sees and does while a session runs (issue 14 item 7): DIR/status.json,
// DIR/control (gaitlab pause / resume-paused / stop), the [notify] command, and run_session()
// with fault handling over the scripted rig of tests/trainer, in simulated time.
#include <doctest/doctest.h>
#include <unistd.h>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include "report_test_util.h"
#include "scripted_rig.h"
#include "session/control_file.h"
#include "session/notifier.h"
#include "session/run_session.h"
#include "session/status_file.h"
#include "trainer/session_dir.h"

using namespace gl::session;
using gl::trainer::OperatorRequest;
using nlohmann::json;

namespace {
const char* kSession = R"(
name = "outputs"
[ga]
generations = 1
initial_gaits = ["walk", "trot", "gallop"]
first_random = 0
[trial]
repeats = 2
)";

void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
}

std::vector<json> json_lines(const std::string& path) {
    std::vector<json> out;
    std::string text = rt::read(path);
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        std::string line = text.substr(pos, nl - pos);
        if (!line.empty()) out.push_back(json::parse(line));
        if (nl == std::string::npos) break;
        pos = nl + 1;
    }
    return out;
}
}  // namespace

TEST_CASE("control file: each request is read once, a stale one is dropped, a bad word ignored") {
    const std::string dir = rt::scratch("control");
    ControlFile c(dir);
    CHECK(c.poll() == OperatorRequest::none);
    write_control_request(dir, OperatorRequest::pause);
    CHECK(rt::read(control_path(dir)) == "pause\n");
    CHECK(c.poll() == OperatorRequest::pause);
    CHECK(c.poll() == OperatorRequest::none);
    write_control_request(dir, OperatorRequest::resume);
    write_control_request(dir, OperatorRequest::stop);  // the later request wins
    CHECK(c.poll() == OperatorRequest::stop);
    write_control_request(dir, OperatorRequest::pause);
    c.discard_stale();
    CHECK(c.poll() == OperatorRequest::none);
    write_file(control_path(dir), "halt\n");
    CHECK(c.poll() == OperatorRequest::none);
    CHECK(c.last_unknown() == "halt");
    CHECK_FALSE(rt::fs::exists(control_path(dir)));
}

TEST_CASE("status file: written whole (temp + rename) with state, pause and counters") {
    const std::string dir = rt::scratch("status");
    StatusFile f(dir);
    gl::trainer::SessionStatus s;
    s.state = "paused";
    s.since = "2026-12-20T01:00:00.000Z";
    s.pause_condition = "battery";
    s.pause_reason = "battery low: 4.41 V (at rest, limit 4.5 V)";
    s.pause_clears = "the supply at rest at or above 4.8 V for 10 s (swap the battery)";
    s.gait = 4;
    s.repeat = 2;
    s.faults["battery"] = 1;
    s.pauses = 1;
    f.status_changed(s);
    CHECK(f.last_error().empty());
    CHECK_FALSE(rt::fs::exists(status_path(dir) + ".tmp"));
    json j = read_status(dir);
    CHECK(j["state"] == "paused");
    CHECK(j["pid"] == static_cast<long>(getpid()));
    CHECK(j["pause"]["condition"] == "battery");
    CHECK(j["pause"]["since"] == "2026-12-20T01:00:00.000Z");
    CHECK(j["trial"]["gait"] == 4);
    CHECK(j["counters"]["faults"]["battery"] == 1);
    CHECK(status_writer_alive(j));
    s.state = "running";
    f.status_changed(s);
    j = read_status(dir);
    CHECK(j["state"] == "running");
    CHECK_FALSE(j.contains("pause"));
    CHECK_THROWS_WITH(read_status(dir + "/none"), doctest::Contains("no status file"));
}

TEST_CASE("notify command: gets the JSON on stdin, a failure or a hang is logged, never fatal") {
    const std::string dir = rt::scratch("notify");
    auto r = run_notify_command("cat > " + dir + "/got.json", R"({"a":1})", 5, "");
    CHECK(r.ok);
    CHECK(rt::read(dir + "/got.json") == R"({"a":1})");
    r = run_notify_command("echo oops; exit 3", "{}", 5, dir + "/log");
    CHECK_FALSE(r.ok);
    CHECK(r.exit_code == 3);
    CHECK(rt::read(dir + "/log") == "oops\n");
    // A command that hangs (and ignores its input) is killed at the timeout, with its children.
    const auto t0 = std::chrono::steady_clock::now();
    r = run_notify_command("sleep 30 & sleep 30", "{}", 0.3, "");
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(r.timed_out);
    CHECK_FALSE(r.ok);
    CHECK(took >= 0.3);
    CHECK(took < 5);

    auto jr = gl::trainer::Journal::create(dir + "/journal.sqlite", kSession, "s.toml");
    gl::config::NotifyConfig cfg;
    cfg.command = "exit 1";
    std::vector<std::string> lines;
    Notifier n(cfg, dir, &jr, [&](const std::string& l) { lines.push_back(l); });
    n.event({5, "2026-12-20T01:00:00.000Z", "pause", "battery low", "{}", 0});
    n.event({6, "2026-12-20T01:00:01.000Z", "session_start", "", "{}", 0});  // not notified
    CHECK(n.sent() == 1);
    CHECK(n.failed() == 1);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].find("notification command failed for pause event 5: exit status 1") == 0);
    auto ev = jr.events("notify_failed");
    REQUIRE(ev.size() == 1);
    CHECK(json::parse(ev[0].detail_json)["event"] == 5);
}

TEST_CASE("run_session with fault handling: status file, control file and notify command see every event") {
    const std::string dir = rt::scratch("supervised") + "/s";
    gl::trainer::test::FakeClock clock;
    gl::trainer::test::ScriptedRig rig(clock);
    rig.script[2] = gl::trainer::test::Act::low_battery;
    rig.world.bus_mv = 4750;
    const std::string notified = dir + "/notified.jsonl";
    auto sd = gl::trainer::create_session_dir_from_text(
        dir, std::string(kSession) + "[notify]\ncommand = \"cat >> " + notified + "; echo >> " + notified + "\"\n",
        "test.toml");
    // The operator: swaps the battery 100 s into the battery pause, pauses the session again
    // after the fourth trial and resumes it 20 minutes later.
    std::vector<std::string> states;
    double battery_pause = -1, operator_pause = -1;
    bool asked = false;
    clock.on_time = [&](double t) {
        json st = read_status(dir);
        const std::string state = st["state"];
        if (states.empty() || states.back() != state) states.push_back(state);
        if (state == "paused" && st["pause"]["condition"] == "battery" && battery_pause < 0) battery_pause = t;
        if (battery_pause >= 0 && t > battery_pause + 100) rig.world.bus_mv = 5200;
        if (!asked && rig.attempts == 4) {
            write_control_request(dir, OperatorRequest::pause);
            asked = true;
        }
        if (state == "paused" && st["pause"]["condition"] == "operator" && operator_pause < 0) operator_pause = t;
        if (operator_pause >= 0 && t > operator_pause + 1200 && !rt::fs::exists(control_path(dir)) && state == "paused")
            write_control_request(dir, OperatorRequest::resume);
    };
    gl::trainer::ProgressReporter quiet;
    SessionRunOptions opt;
    opt.write_report = false;
    opt.clock = &clock;
    opt.probe = &rig;
    opt.setup_json = R"({"robot":"scripted"})";
    auto res = run_session(sd, rig, rig, quiet, opt);
    CHECK(res.summary.complete);
    CHECK(res.summary.valid_trials == 6);

    json st = read_status(dir);
    CHECK(st["state"] == "complete");
    CHECK(st["counters"]["pauses"] == 2);
    CHECK(st["counters"]["resumes"] == 2);
    CHECK(st["counters"]["faults"]["battery"] == 1);
    CHECK(st["counters"]["valid"] == 6);
    CHECK(st["counters"]["invalid"] == 1);
    // As seen between the clock's steps (the final "complete" comes after the last one).
    CHECK(states == std::vector<std::string>{"starting", "running", "paused", "running", "paused", "running"});

    auto& j = sd.journal;
    auto starts = j.events("session_start");
    REQUIRE(starts.size() == 1);
    CHECK(starts[0].detail_json == R"({"robot":"scripted"})");
    auto ends = j.events("session_end");
    REQUIRE(ends.size() == 1);
    CHECK(json::parse(ends[0].detail_json)["state"] == "complete");
    auto pauses = j.events("pause");
    REQUIRE(pauses.size() == 2);
    CHECK(json::parse(pauses[1].detail_json)["condition"] == "operator");
    // The notify command saw the fault, both pauses and both resumes, in order, each with the status.
    auto got = json_lines(notified);
    REQUIRE(got.size() == 5);
    const char* kinds[] = {"fault", "pause", "resume", "pause", "resume"};
    for (int i = 0; i < 5; ++i) {
        CHECK(got[i]["event"]["kind"] == kinds[i]);
        CHECK(got[i]["session"] == dir);
        CHECK(got[i]["status"].contains("counters"));
    }
    CHECK(got[1]["event"]["detail"]["condition"] == "battery");
    CHECK(got[1]["status"]["state"] == "paused");
    CHECK(j.events("notify_failed").empty());
    CHECK(rig.releases == 3);  // two pauses and the end
}
