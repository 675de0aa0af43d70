#include <algorithm>
#include <cstdio>
#include <map>
#include "command.h"

namespace gl::cli {
namespace {
std::map<std::string, SetupFn>& registry() {
    static std::map<std::string, SetupFn> r;
    return r;
}
}  // namespace

CommandRegistrar::CommandRegistrar(const char* name, SetupFn setup) { registry().emplace(name, std::move(setup)); }
}  // namespace gl::cli

// NOLINTNEXTLINE(bugprone-exception-escape): only the subcommand set-up before the try throws, and its options are fixed
int main(int argc, char** argv) {
    CLI::App app{"gaitlab: teach a servo quadruped with an active back to walk"};
    app.require_subcommand(1);
    for (auto& [name, setup] : gl::cli::registry()) setup(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const gl::cli::Exit& e) {
        return e.code;
    } catch (const std::exception& e) {
        std::string cmd = app.get_subcommands().empty() ? "" : app.get_subcommands().front()->get_name();
        std::fprintf(stderr, "gaitlab %s: %s\n", cmd.c_str(), e.what());
        return 1;
    }
    return 0;
}
