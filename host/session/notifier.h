// The optional notification command of a session file (`[notify] command = "..."`, issue 14
// item 7): run with /bin/sh -c for each pause, fault and resume, with one JSON object on its
// standard input (the event and the session status, docs/faults.md), its output appended to
// DIR/notify.log. It runs while the session waits, for at most timeout_s: then it is killed.
// A command that fails or times out is logged (the console and a journal event
// `notify_failed`), never fatal.
#pragma once
#include <functional>
#include <string>
#include "config/session_config.h"
#include "trainer/journal.h"
#include "trainer/session_status.h"

namespace gl::session {

struct CommandResult {
    bool ok = false;         // exited with status 0 within the timeout
    bool timed_out = false;  // killed at the timeout
    int exit_code = -1;      // when it exited
    double wall_s = 0;       // how long it ran
    std::string error;       // why not ok, for people
};

// Runs `command` with `input` on stdin; stdout and stderr appended to log_path (empty: discarded).
CommandResult run_notify_command(const std::string& command, const std::string& input, double timeout_s,
                                 const std::string& log_path);

class Notifier final : public trainer::SessionObserver {
public:
    // journal may be null (failures then only go to log_line).
    Notifier(config::NotifyConfig cfg, std::string dir, trainer::Journal* journal,
             std::function<void(const std::string&)> log_line);
    void status_changed(const trainer::SessionStatus& s) override { status_ = s; }
    void event(const trainer::JournalEvent& e) override;
    int sent() const { return sent_; }
    int failed() const { return failed_; }

private:
    config::NotifyConfig cfg_;
    std::string dir_;
    trainer::Journal* journal_;
    std::function<void(const std::string&)> log_line_;
    trainer::SessionStatus status_;
    int sent_ = 0, failed_ = 0;
};

}  // namespace gl::session
