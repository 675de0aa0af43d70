// The one error type of the config files: what went wrong, in which file, at which line, for
// which key, so an operator can fix the file without guessing.
#pragma once
#include <stdexcept>
#include <string>

namespace gl::config {

class ConfigError : public std::runtime_error {
public:
    ConfigError(std::string file, int line, std::string key, const std::string& message)
        : std::runtime_error(file + ":" + std::to_string(line) + ": " +
                             (key.empty() ? std::string() : "key '" + key + "': ") + message),
          file_(std::move(file)),
          line_(line),
          key_(std::move(key)) {}
    const std::string& file() const { return file_; }
    int line() const { return line_; }               // 1-based; 0 when unknown
    const std::string& key() const { return key_; }  // dotted path, e.g. "ga.rho"

private:
    std::string file_;
    int line_;
    std::string key_;
};

}  // namespace gl::config
