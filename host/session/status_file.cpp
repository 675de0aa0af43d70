#include "session/status_file.h"
#include <signal.h>
#include <unistd.h>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace gl::session {

std::string status_path(const std::string& dir) { return (std::filesystem::path(dir) / "status.json").string(); }

nlohmann::json status_json(const trainer::SessionStatus& s, long pid) {
    nlohmann::json j;
    j["state"] = s.state;
    j["since"] = s.since;
    j["updated"] = s.updated;
    j["pid"] = pid;
    j["trial"] = {{"generation", s.generation}, {"generations", s.generations}, {"gait", s.gait},
                  {"repeat", s.repeat},         {"repeats", s.repeats},         {"attempt", s.attempt},
                  {"direction", s.direction}};
    j["trials_done"] = s.trials_done;
    j["trials_total"] = s.trials_total;
    if (s.state == "paused")
        j["pause"] = {{"condition", s.pause_condition},
                      {"reason", s.pause_reason},
                      {"since", s.since},
                      {"clears", s.pause_clears},
                      {"next_check_in", s.next_check}};
    j["counters"] = {{"attempts", s.attempts}, {"valid", s.valid},     {"invalid", s.invalid},
                     {"pauses", s.pauses},     {"resumes", s.resumes}, {"faults", s.faults}};
    if (!s.last_fault.empty()) j["last_fault"] = {{"reason", s.last_fault}, {"time", s.last_fault_time}};
    if (!s.message.empty()) j["message"] = s.message;
    return j;
}

nlohmann::json read_status(const std::string& dir) {
    const std::string path = status_path(dir);
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": no status file (is a session running in " + dir + "?)");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(path + ": not a status file: " + e.what());
    }
}

bool status_writer_alive(const nlohmann::json& status) {
    long pid = status.value("pid", 0L);
    if (pid <= 0) return false;
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

StatusFile::StatusFile(std::string dir) : dir_(std::move(dir)) {}

void StatusFile::status_changed(const trainer::SessionStatus& s) {
    const std::string path = status_path(dir_);
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << status_json(s, static_cast<long>(getpid())).dump(2) << "\n";
        if (!out.flush()) {
            error_ = tmp + ": cannot write";
            return;
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    error_ = ec ? path + ": " + ec.message() : "";
}

}  // namespace gl::session
