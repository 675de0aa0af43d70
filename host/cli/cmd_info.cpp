// gaitlab info --port PATH: connect, print the board's HELLO as JSON.
#include <cstdio>
#include <iostream>
#include <memory>

#include "command.h"
#include "link/client.h"
#include "link/hello_json.h"

namespace {
struct InfoArgs {
    std::string port;
    unsigned baud = 115200;
    double timeout_s = 4.0;
};

gl::cli::CommandRegistrar reg("info", [](CLI::App& app) {
    auto a = std::make_shared<InfoArgs>();
    auto* sub = app.add_subcommand("info", "Connect to a board (or gaitlab-emu) and print its HELLO as JSON");
    sub->add_option("--port", a->port, "serial port or pty path")->required();
    sub->add_option("--baud", a->baud, "baud rate")->capture_default_str();
    sub->add_option("--timeout", a->timeout_s, "seconds to wait for HELLO")->capture_default_str();
    sub->callback([a] {
        gl::link::ClientOptions o;
        o.port = a->port;
        o.baud = a->baud;
        o.hello_timeout = std::chrono::milliseconds(static_cast<long>(a->timeout_s * 1000));
        gl::link::Client c(o);
        gl::proto::HelloBody h = c.connect();
        auto j = gl::link::hello_to_json(h);
        j["port"] = a->port;
        std::cout << j.dump(2) << std::endl;
    });
});
}  // namespace
