// Reads a session file (TOML): every GA and trial setting of spec §6-7. Absent keys keep the
// paper's defaults (SessionConfig{}); unknown keys, wrong types and out-of-range values are
// ConfigError naming file, line and key. See config/session.toml for the format.
#pragma once
#include <string>
#include <string_view>
#include "config/session_config.h"

namespace gl::config {

SessionConfig load_session_file(const std::string& path);
// Same, from text already in memory (e.g. the copy stored in a journal); source names it in errors.
SessionConfig load_session_text(std::string_view text, const std::string& source);

// Reads a whole file into a string; throws std::runtime_error naming the path on failure.
std::string read_text_file(const std::string& path);

}  // namespace gl::config
