#include "session/session_overrides.h"

#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

namespace gl::session {

std::string apply_session_overrides(const std::string& text, const std::string& source,
                                    std::optional<unsigned long long> seed, std::optional<int> generations) {
    if (!seed && !generations) return text;
    toml::table t;
    try {
        t = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        std::ostringstream o;
        o << source << ":" << e.source().begin.line << ": " << e.description();
        throw std::runtime_error(o.str());
    }
    if (!t.contains("ga")) t.insert("ga", toml::table{});
    toml::table* ga = t["ga"].as_table();
    if (!ga) throw std::runtime_error(source + ": 'ga' is not a table");
    if (seed) ga->insert_or_assign("seed", static_cast<int64_t>(*seed));
    if (generations) ga->insert_or_assign("generations", static_cast<int64_t>(*generations));
    std::ostringstream o;
    o << "# " << source << " with command-line overrides\n" << t << "\n";
    return o.str();
}

}  // namespace gl::session
