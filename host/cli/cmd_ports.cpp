// gaitlab ports: serial ports, with the ones that look like a robot board marked.
#include <cstdio>
#include <iostream>
#include <memory>

#include "command.h"
#include "link/port_list.h"

namespace {
gl::cli::CommandRegistrar reg("ports", [](CLI::App& app) {
    auto* sub = app.add_subcommand("ports", "List serial ports; boards are found by USB VID/PID");
    sub->callback([] {
        auto ports = gl::link::list_ports();
        if (ports.empty()) {
            std::cout << "no serial ports found\n";
            return;
        }
        for (const auto& p : ports) {
            std::printf("%-20s %-6s", p.path.c_str(), p.transport.c_str());
            if (p.usb_vid >= 0) std::printf(" %04x:%04x", p.usb_vid, p.usb_pid);
            std::printf(" %s", p.description.c_str());
            if (!p.board.empty()) std::printf("  <- board: %s", p.board.c_str());
            std::printf("\n");
        }
    });
});
}  // namespace
