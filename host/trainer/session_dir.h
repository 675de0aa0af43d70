// A training session's directory: DIR/journal.sqlite (the truth) and DIR/trials.csv (export).
// `gaitlab train --config FILE --out DIR` creates one; `gaitlab train --resume DIR` reopens it and
// reads the session settings from the journal (the file on disk may have changed since).
#pragma once
#include <string>
#include "config/session_config.h"
#include "trainer/journal.h"

namespace gl::trainer {

struct SessionDir {
    std::string dir;
    Journal journal;
    config::SessionConfig config;
};

std::string journal_path(const std::string& dir);     // DIR/journal.sqlite
std::string trials_csv_path(const std::string& dir);  // DIR/trials.csv

// Creates DIR if needed; error if DIR already holds a journal. Session file errors are
// config::ConfigError (file, line, key).
SessionDir create_session_dir(const std::string& dir, const std::string& session_file);
// Error if DIR has no journal.
SessionDir resume_session_dir(const std::string& dir);

}  // namespace gl::trainer

namespace gl::trainer {
// As create_session_dir, from the session text itself (e.g. a file with command-line
// overrides applied); source names where it came from in errors and in the journal.
SessionDir create_session_dir_from_text(const std::string& dir, const std::string& text, const std::string& source);
}  // namespace gl::trainer
