// gaitlab-emu in real time (the link client waits for replies on the wall clock), a client
// connected to its pty, and the trainer's LinkTrialRobot on that client with no settling (the
// tests look at states, not at a settled twin).
#pragma once
#include <doctest/doctest.h>

#include <string>
#include <utility>
#include <vector>

#include "core/defaults.h"
#include "emu_process.h"
#include "link/client.h"
#include "rig/link_trial_robot.h"
#include "trainer/session_clock.h"

namespace gl::rig_test {

inline link::ClientOptions emu_client_options(emu_test::EmuProcess& emu) {
    REQUIRE(emu.started());
    link::ClientOptions o;
    o.port = emu.read_line();
    REQUIRE(!o.port.empty());
    return o;
}

// The steady clock's seconds with waits that pass at once: the robot does not settle.
class NoSettleClock final : public trainer::Clock {
public:
    double now_s() override { return steady_.now_s(); }
    void sleep_s(double) override {}

private:
    trainer::SteadyClock steady_;
};

inline rig::LinkTrialRobotOptions no_settling() {
    static NoSettleClock clock;
    rig::LinkTrialRobotOptions ro;
    ro.clock = &clock;
    return ro;
}

struct EmuRobot {
    emu_test::EmuProcess emu;
    link::Client client;
    rig::LinkTrialRobot robot;

    explicit EmuRobot(std::vector<std::string> emu_args = {})
        : emu(std::move(emu_args)),
          client(emu_client_options(emu)),
          robot(client, default_robot_config(), no_settling()) {
        client.connect();
    }
};

}  // namespace gl::rig_test
