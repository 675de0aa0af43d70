#include "session/notifier.h"
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>
#include "session/status_file.h"

namespace gl::session {

CommandResult run_notify_command(const std::string& command, const std::string& input, double timeout_s,
                                 const std::string& log_path) {
    CommandResult r;
    // The input goes through an unlinked temporary file, not a pipe: a command that never reads
    // its stdin can then neither block the session nor kill it with SIGPIPE.
    char in_name[] = "/tmp/gaitlab-notify-XXXXXX";
    int in_fd = ::mkstemp(in_name);
    if (in_fd < 0) {
        r.error = "cannot create the input file";
        return r;
    }
    ::unlink(in_name);
    if (::write(in_fd, input.data(), input.size()) != static_cast<ssize_t>(input.size()) ||
        ::lseek(in_fd, 0, SEEK_SET) != 0) {
        ::close(in_fd);
        r.error = "cannot write the input file";
        return r;
    }
    int out_fd = log_path.empty() ? ::open("/dev/null", O_WRONLY)
                                  : ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (out_fd < 0) {
        ::close(in_fd);
        r.error = "cannot open " + (log_path.empty() ? std::string("/dev/null") : log_path);
        return r;
    }
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = ::fork();
    if (pid < 0) {
        ::close(in_fd);
        ::close(out_fd);
        r.error = "fork failed";
        return r;
    }
    if (pid == 0) {
        ::setpgid(0, 0);  // its own process group: the timeout kills its children too
        ::dup2(in_fd, 0);
        ::dup2(out_fd, 1);
        ::dup2(out_fd, 2);
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    ::setpgid(pid, pid);
    ::close(in_fd);
    ::close(out_fd);
    int status = 0;
    while (true) {
        pid_t w = ::waitpid(pid, &status, WNOHANG);
        r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (w == pid) break;
        if (w < 0) {
            r.error = "waitpid failed";
            return r;
        }
        if (r.wall_s >= timeout_s) {
            ::kill(-pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            r.timed_out = true;
            r.error = "timed out after " + std::to_string(static_cast<int>(timeout_s * 1000)) + " ms (killed)";
            return r;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the child's own time: polled, not slept on
    }
    if (WIFEXITED(status)) {
        r.exit_code = WEXITSTATUS(status);
        r.ok = r.exit_code == 0;
        if (!r.ok) r.error = "exit status " + std::to_string(r.exit_code);
    } else if (WIFSIGNALED(status)) r.error = "killed by signal " + std::to_string(WTERMSIG(status));
    return r;
}

Notifier::Notifier(config::NotifyConfig cfg, std::string dir, trainer::Journal* journal,
                   std::function<void(const std::string&)> log_line)
    : cfg_(std::move(cfg)), dir_(std::move(dir)), journal_(journal), log_line_(std::move(log_line)) {}

void Notifier::event(const trainer::JournalEvent& e) {
    if (cfg_.command.empty()) return;
    if (e.kind != "pause" && e.kind != "fault" && e.kind != "resume") return;
    nlohmann::json j;
    j["session"] = dir_;
    j["event"] = {{"id", e.id},
                  {"time", e.wall_time},
                  {"kind", e.kind},
                  {"reason", e.reason},
                  {"detail", nlohmann::json::parse(e.detail_json.empty() ? "{}" : e.detail_json)},
                  {"trial_id", e.trial_id}};
    j["status"] = status_json(status_, static_cast<long>(getpid()));
    const std::string log = (std::filesystem::path(dir_) / "notify.log").string();
    CommandResult r = run_notify_command(cfg_.command, j.dump() + "\n", cfg_.timeout_s, log);
    ++sent_;
    if (r.ok) return;
    ++failed_;
    const std::string line = "notification command failed for " + e.kind + " event " + std::to_string(e.id) + ": " +
                             r.error + " (see " + log + ")";
    if (log_line_) log_line_(line);
    if (journal_) {
        trainer::JournalEvent f;
        f.kind = "notify_failed";
        f.reason = line;
        f.detail_json = nlohmann::json{
            {"event", e.id},
            {"error", r.error},
            {"timed_out", r.timed_out},
            {"exit_code", r.exit_code},
            {"wall_s",
             r.wall_s}}.dump();
        journal_->commit_event(f);
    }
}

}  // namespace gl::session
