#include "trainer/session_dir.h"
#include <filesystem>
#include "config/session_file.h"

namespace gl::trainer {

std::string journal_path(const std::string& dir) { return (std::filesystem::path(dir) / "journal.sqlite").string(); }
std::string trials_csv_path(const std::string& dir) { return (std::filesystem::path(dir) / "trials.csv").string(); }

SessionDir create_session_dir(const std::string& dir, const std::string& session_file) {
    return create_session_dir_from_text(dir, config::read_text_file(session_file), session_file);
}

SessionDir create_session_dir_from_text(const std::string& dir, const std::string& text, const std::string& source) {
    config::SessionConfig cfg = config::load_session_text(text, source);  // validate before creating anything
    std::filesystem::create_directories(dir);
    Journal j = Journal::create(journal_path(dir), text, source);
    return {dir, std::move(j), std::move(cfg)};
}

SessionDir resume_session_dir(const std::string& dir) {
    Journal j = Journal::open(journal_path(dir));
    config::SessionConfig cfg =
        config::load_session_text(j.session_text(), j.path() + " (session from " + j.session_source() + ")");
    return {dir, std::move(j), std::move(cfg)};
}

}  // namespace gl::trainer
