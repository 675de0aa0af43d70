#include "session/session_overrides.h"

#include <regex>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

namespace gl::session {

namespace {

// Sets key = value inside the [ga] table of the text, keeping every other line (and comment)
// as written: the journal then stores the user's file with only the overridden values changed.
std::string set_ga_key(const std::string& text, const std::string& key, const std::string& value) {
    std::istringstream in(text);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    const std::regex table(R"(^\s*\[\s*([A-Za-z0-9_.-]+)\s*\]\s*(#.*)?$)");
    const std::regex assign("^(\\s*" + key + "\\s*=\\s*)([^#]*?)(\\s*#.*)?$");
    int ga_header = -1;
    bool in_ga = false, done = false;
    for (size_t i = 0; i < lines.size() && !done; ++i) {
        std::smatch m;
        if (std::regex_match(lines[i], m, table)) {
            in_ga = m[1] == "ga";
            if (in_ga) ga_header = static_cast<int>(i);
            continue;
        }
        if (in_ga && std::regex_match(lines[i], m, assign)) {
            lines[i] = m[1].str() + value + (m[3].matched ? m[3].str() : "") + "  # command-line override";
            done = true;
        }
    }
    if (!done) {
        if (ga_header >= 0)
            lines.insert(lines.begin() + ga_header + 1, key + " = " + value + "  # command-line override");
        else {
            lines.push_back("[ga]");
            lines.push_back(key + " = " + value + "  # command-line override");
        }
    }
    std::ostringstream out;
    for (auto& l : lines) out << l << "\n";
    return out.str();
}

}  // namespace

std::string apply_session_overrides(const std::string& text, const std::string& source,
                                    std::optional<unsigned long long> seed, std::optional<int> generations) {
    std::string out = text;
    if (seed) out = set_ga_key(out, "seed", std::to_string(*seed));
    if (generations) out = set_ga_key(out, "generations", std::to_string(*generations));
    // Check the edit did what it says (e.g. a [ga] written as an inline table is not handled).
    toml::table t;
    try {
        t = toml::parse(out, source);
    } catch (const toml::parse_error& e) {
        std::ostringstream o;
        o << source << ":" << e.source().begin.line << ": " << e.description();
        throw std::runtime_error(o.str());
    }
    if (seed && t["ga"]["seed"].value<int64_t>() != static_cast<int64_t>(*seed))
        throw std::runtime_error(source + ": could not apply --seed (write ga.seed as a plain key of a [ga] table)");
    if (generations && t["ga"]["generations"].value<int64_t>() != *generations)
        throw std::runtime_error(
            source + ": could not apply --generations (write ga.generations as a plain key of a [ga] table)");
    return out;
}

}  // namespace gl::session
