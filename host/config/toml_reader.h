// Typed, range-checked reads from a toml++ table that throw ConfigError naming file, line and
// dotted key. Every table is also checked for unknown keys, so a typo ("mutaton_probability")
// is an error instead of a silently ignored setting.
#pragma once
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>
#include <toml++/toml.h>
#include "config/config_error.h"

namespace gl::config {

class TomlReader {
public:
    explicit TomlReader(std::string file) : file_(std::move(file)) {}

    // Parses TOML text; syntax errors become ConfigError with the parser's line.
    toml::table parse(std::string_view text) const;

    [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& msg) const;

    // Sub-table at key, or nullptr when absent. A key holding a non-table is an error.
    const toml::table* table(const toml::table& t, std::string_view key, const std::string& path) const;

    // Each read leaves `out` untouched when the key is absent (keeping the default).
    void read(const toml::table& t, std::string_view key, const std::string& path, double& out, double min,
              double max) const;
    void read(const toml::table& t, std::string_view key, const std::string& path, int& out, long long min,
              long long max) const;
    void read(const toml::table& t, std::string_view key, const std::string& path, bool& out) const;
    void read(const toml::table& t, std::string_view key, const std::string& path, std::string& out) const;
    void read(const toml::table& t, std::string_view key, const std::string& path, std::vector<std::string>& out) const;

    // A number (integer or float) node as double, or an error naming the key.
    double number(const toml::node& n, const std::string& path) const;

    void reject_unknown_keys(const toml::table& t, const std::string& path,
                             std::initializer_list<std::string_view> allowed) const;

    static std::string join(const std::string& path, std::string_view key);
    const std::string& file() const { return file_; }

private:
    std::string file_;
};

}  // namespace gl::config
