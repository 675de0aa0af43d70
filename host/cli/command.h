// Registry of gaitlab subcommands. Each cmd_*.cpp defines one static CommandRegistrar whose
// setup function adds its subcommand to the app; main() runs them all, then parses.
//
// A subcommand's callback reports its exit status by throwing gl::cli::Exit{code} (or any
// std::exception, which main prints as "gaitlab <cmd>: <what>" and exits with 1).
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

namespace gl::cli {

struct Exit {
    int code;
};

using SetupFn = std::function<void(CLI::App& app)>;

struct CommandRegistrar {
    CommandRegistrar(const char* name, SetupFn setup);
};

}  // namespace gl::cli
