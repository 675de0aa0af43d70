// Command-line overrides of a session file (--seed, --generations), applied to the TOML text
// itself so that the journal stores the settings actually used and a resume reproduces them.
#pragma once
#include <optional>
#include <string>

namespace gl::session {

std::string apply_session_overrides(const std::string& text, const std::string& source,
                                    std::optional<unsigned long long> seed, std::optional<int> generations);

}  // namespace gl::session
