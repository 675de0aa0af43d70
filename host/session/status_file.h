// DIR/status.json: what a running session is doing and why it waits (issue 14 item 7), always
// current: rewritten whenever the state or a counter changes (a temporary file renamed into
// place, so a reader never sees half a file). The fields are listed in docs/faults.md.
#pragma once
#include <string>
#include <nlohmann/json.hpp>
#include "trainer/session_status.h"

namespace gl::session {

std::string status_path(const std::string& dir);  // DIR/status.json
nlohmann::json status_json(const trainer::SessionStatus& s, long pid);
// Reads DIR/status.json; throws std::runtime_error naming the file when absent or corrupt.
nlohmann::json read_status(const std::string& dir);
// Whether the process that wrote the status is still running on this machine.
bool status_writer_alive(const nlohmann::json& status);

class StatusFile final : public trainer::SessionObserver {
public:
    explicit StatusFile(std::string dir);
    void status_changed(const trainer::SessionStatus& s) override;
    // An error writing the file (full disk) is kept here, not thrown: the session goes on.
    const std::string& last_error() const { return error_; }

private:
    std::string dir_;
    std::string error_;
};

}  // namespace gl::session
