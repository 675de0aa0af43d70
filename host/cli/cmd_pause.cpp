// gaitlab pause DIR / resume-paused DIR / stop DIR / status DIR: the operator's hold on a
// running `gaitlab train` session (issue 14 item 7). The request goes through DIR/control
// (session/control_file.h: why a file and not a signal); the session acknowledges it in
// DIR/status.json, which these commands wait for and print.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "command.h"
#include "session/control_file.h"
#include "session/status_file.h"
#include "trainer/session_dir.h"

namespace {

using gl::trainer::OperatorRequest;

struct ControlArgs {
    std::string dir;
    double wait_s = 60;
};

std::string describe(const nlohmann::json& st) {
    std::string s = st.value("state", std::string("?")) + " since " + st.value("since", std::string("?"));
    if (st.contains("pause")) {
        const auto& p = st["pause"];
        s += " (" + p.value("condition", std::string()) + ": " + p.value("reason", std::string()) +
             "; goes on at: " + p.value("clears", std::string()) + ")";
    }
    if (st.contains("trial") && st["trial"].value("gait", 0) > 0)
        s += "; gait " + std::to_string(st["trial"].value("gait", 0)) + " repeat " +
             std::to_string(st["trial"].value("repeat", 0)) + ", " + std::to_string(st.value("trials_done", 0)) + "/" +
             std::to_string(st.value("trials_total", 0)) + " trials";
    return s;
}

nlohmann::json running_status(const std::string& dir) {
    if (!std::filesystem::exists(gl::trainer::journal_path(dir)))
        throw std::runtime_error(dir + ": no session here (no journal.sqlite)");
    nlohmann::json st = gl::session::read_status(dir);
    const std::string state = st.value("state", std::string());
    if ((state != "running" && state != "paused" && state != "starting") || !gl::session::status_writer_alive(st))
        throw std::runtime_error(dir + ": no session running (" + describe(st) + ")");
    return st;
}

// Writes the request, then waits for the session to show `until` in its status file.
void request(const ControlArgs& a, OperatorRequest r, const std::function<bool(const std::string&)>& until) {
    running_status(a.dir);
    gl::session::write_control_request(a.dir, r);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait_s);
    nlohmann::json st;
    while (true) {
        st = gl::session::read_status(a.dir);
        if (until(st.value("state", std::string()))) break;
        if (!gl::session::status_writer_alive(st))
            throw std::runtime_error(a.dir + ": the session ended (" + describe(st) + ")");
        if (std::chrono::steady_clock::now() > deadline) {
            std::printf("%s requested; the session takes it after its current trial (now %s)\n",
                        gl::trainer::to_string(r), describe(st).c_str());
            return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // polling another process's file
    }
    std::printf("%s\n", describe(st).c_str());
}

CLI::App* add(CLI::App& app, const char* name, const char* help, const std::shared_ptr<ControlArgs>& a) {
    auto* sub = app.add_subcommand(name, help);
    sub->add_option("dir", a->dir, "session directory")->required();
    sub->add_option("--wait", a->wait_s, "seconds to wait for the session to acknowledge")->capture_default_str();
    return sub;
}

gl::cli::CommandRegistrar reg_pause("pause", [](CLI::App& app) {
    auto a = std::make_shared<ControlArgs>();
    add(app, "pause", "Pause a running training session after its current trial (servos released)", a)->callback([a] {
        request(*a, OperatorRequest::pause, [](const std::string& s) { return s == "paused"; });
    });
});

gl::cli::CommandRegistrar reg_resume("resume-paused", [](CLI::App& app) {
    auto a = std::make_shared<ControlArgs>();
    add(app, "resume-paused", "Let a paused training session go on now (whatever paused it)", a)->callback([a] {
        nlohmann::json st = running_status(a->dir);
        if (st.value("state", std::string()) != "paused")
            throw std::runtime_error(a->dir + ": the session is not paused (" + describe(st) + ")");
        request(*a, OperatorRequest::resume, [](const std::string& s) { return s != "paused"; });
    });
});

gl::cli::CommandRegistrar reg_stop("stop", [](CLI::App& app) {
    auto a = std::make_shared<ControlArgs>();
    add(app, "stop", "Stop a running training session after its current trial (resume it with train --resume)", a)
        ->callback([a] {
            request(*a, OperatorRequest::stop, [](const std::string& s) { return s == "stopped" || s == "complete"; });
        });
});

gl::cli::CommandRegistrar reg_status("status", [](CLI::App& app) {
    auto a = std::make_shared<ControlArgs>();
    auto* sub = app.add_subcommand("status", "Print a session's status file (what it does, why it waits)");
    sub->add_option("dir", a->dir, "session directory")->required();
    sub->callback([a] {
        nlohmann::json st = gl::session::read_status(a->dir);
        st["running"] = gl::session::status_writer_alive(st) &&
                        (st.value("state", std::string()) == "running" || st.value("state", std::string()) == "paused");
        std::printf("%s\n", st.dump(2).c_str());
    });
});

}  // namespace
