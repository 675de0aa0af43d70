#include "config/toml_reader.h"
#include <cmath>

namespace gl::config {

std::string TomlReader::join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

toml::table TomlReader::parse(std::string_view text) const {
    try {
        return toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
        throw ConfigError(file_, static_cast<int>(e.source().begin.line), "",
                          "TOML syntax error: " + std::string(e.description()));
    }
}

void TomlReader::fail(const toml::node* node, const std::string& key, const std::string& msg) const {
    int line = node ? static_cast<int>(node->source().begin.line) : 0;
    throw ConfigError(file_, line, key, msg);
}

const toml::table* TomlReader::table(const toml::table& t, std::string_view key, const std::string& path) const {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(n, join(path, key), "must be a table");
    return n->as_table();
}

double TomlReader::number(const toml::node& n, const std::string& path) const {
    if (auto v = n.value_exact<int64_t>()) return static_cast<double>(*v);
    if (auto v = n.value_exact<double>()) {
        if (!std::isfinite(*v)) fail(&n, path, "must be a finite number");
        return *v;
    }
    fail(&n, path, "must be a number");
}

void TomlReader::read(const toml::table& t, std::string_view key, const std::string& path, double& out, double min,
                      double max) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    const std::string full = join(path, key);
    double v = number(*n, full);
    if (v < min || v > max)
        fail(n, full,
             "value " + std::to_string(v) + " outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    out = v;
}

void TomlReader::read(const toml::table& t, std::string_view key, const std::string& path, int& out, long long min,
                      long long max) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    const std::string full = join(path, key);
    auto v = n->value_exact<int64_t>();
    if (!v) fail(n, full, "must be an integer");
    if (*v < min || *v > max)
        fail(n, full,
             "value " + std::to_string(*v) + " outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    out = static_cast<int>(*v);
}

void TomlReader::read(const toml::table& t, std::string_view key, const std::string& path, bool& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    auto v = n->value_exact<bool>();
    if (!v) fail(n, join(path, key), "must be true or false");
    out = *v;
}

void TomlReader::read(const toml::table& t, std::string_view key, const std::string& path, std::string& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    auto v = n->value_exact<std::string>();
    if (!v) fail(n, join(path, key), "must be a string");
    out = *v;
}

void TomlReader::read(const toml::table& t, std::string_view key, const std::string& path,
                      std::vector<std::string>& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    const std::string full = join(path, key);
    const toml::array* a = n->as_array();
    if (!a) fail(n, full, "must be an array of strings");
    std::vector<std::string> result;
    for (std::size_t i = 0; i < a->size(); ++i) {
        auto v = (*a)[i].value_exact<std::string>();
        if (!v) fail(&(*a)[i], full + "[" + std::to_string(i) + "]", "must be a string");
        result.push_back(*v);
    }
    out = std::move(result);
}

void TomlReader::reject_unknown_keys(const toml::table& t, const std::string& path,
                                     std::initializer_list<std::string_view> allowed) const {
    for (auto&& [k, v] : t) {
        bool known = false;
        for (auto a : allowed) known = known || (k.str() == a);
        if (!known) {
            std::string list;
            for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            fail(&v, join(path, k.str()), "unknown key (expected one of: " + list + ")");
        }
    }
}

}  // namespace gl::config
