// The rig's health checks and recovery actions over the serial link (trainer/rig_probe.h):
// the board is pinged before each trial; when it does not answer it is connected again on its
// port, or, when that port is gone, found by its USB serial number (or VID:PID) under whatever
// name it has now (link/port_list.h) and given the robot description again. The supply voltage
// is the board's last TELEMETRY; the camera is reopened through the rig's function.
#pragma once
#include <functional>
#include <string>
#include <vector>
#include "link/client.h"
#include "link/port_list.h"
#include "rig/link_trial_robot.h"
#include "trainer/rig_probe.h"

namespace gl::rig {

struct LinkProbeOptions {
    std::function<std::vector<link::PortInfo>()> list_ports;  // default: link::list_ports
    // Closes and opens the camera again (empty: the camera cannot be reopened, reports success).
    std::function<bool(std::string& why)> reopen_camera;
    // Switches the servos off (empty: two STOPs, which leave any state idle and limp,
    // docs/protocol.md 3.4).
    std::function<void()> release;
};

class LinkProbe final : public trainer::RigProbe {
public:
    LinkProbe(link::Client& client, LinkTrialRobot& robot, LinkProbeOptions opts = {});

    trainer::BoardCheck check_board() override;
    trainer::BoardIdentity board_identity() override;
    std::optional<trainer::BatteryReading> battery() override;
    bool reopen_camera(std::string& why) override;
    void release_servos() noexcept override;

private:
    void learn_port();  // the USB serial / VID:PID of the port in use
    bool try_connect(std::string& why);

    link::Client& client_;
    LinkTrialRobot& robot_;
    LinkProbeOptions opts_;
    trainer::BoardIdentity id_;
};

}  // namespace gl::rig
