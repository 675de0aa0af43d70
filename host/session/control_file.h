// The operator's requests to a running session through its directory: `gaitlab pause DIR`,
// `gaitlab resume-paused DIR` and `gaitlab stop DIR` write DIR/control (one word: pause, resume
// or stop; written to a temporary name and renamed, so the session never reads half a word),
// and the session's ControlFile consumes it (reads and removes it) before each trial and every
// poll of a pause. A file in the directory rather than a signal to a pid: it needs no process
// id (none to go stale or be reused), works for any user who may write the directory, holds a
// request made while the session is between two polls, and is polled on the session's own
// clock, so the tests drive it in simulated time.
#pragma once
#include <string>
#include "trainer/pause_control.h"

namespace gl::session {

std::string control_path(const std::string& dir);  // DIR/control

// Writes the request for the session in dir (throws std::runtime_error naming the file).
void write_control_request(const std::string& dir, trainer::OperatorRequest r);

class ControlFile final : public trainer::OperatorControl {
public:
    explicit ControlFile(std::string dir) : dir_(std::move(dir)) {}
    // A stale request left from an earlier process is dropped at the start of a run.
    void discard_stale();
    trainer::OperatorRequest poll() override;
    // The text of the last request that was not one of the words (for the log), else empty.
    const std::string& last_unknown() const { return unknown_; }

private:
    std::string dir_;
    std::string unknown_;
};

}  // namespace gl::session
