// What the fault handling asks of the rig besides TrialRobot and PoseStream: health figures
// read from the normal channels (TELEMETRY bus voltage, HELLO, the link) and the recovery
// actions (reopen the camera, find the board again, release the servos). rig/link_probe.h
// implements it over the serial link; tests script it.
#pragma once
#include <optional>
#include <string>

namespace gl::trainer {

// The board as its HELLO and its USB port describe it.
struct BoardIdentity {
    std::string port;         // where it was found last
    int robot_id = -1;        // HELLO robot_id (-1: not known)
    int boot_counter = -1;    // HELLO boot_counter
    int fw_version = -1;      // HELLO fw_version (major << 8 | minor)
    std::string reset_cause;  // HELLO reset_cause: unknown, power_on, external, brown_out, watchdog, software
    std::string usb_serial;   // USB serial number of the port (empty: none, e.g. a pty)
    int usb_vid = -1, usb_pid = -1;
    long resets_seen = 0;  // resets the host noticed (unsolicited HELLOs) since it started
};

struct BoardCheck {
    bool ok = false;            // the board answers
    bool reconnected = false;   // it had to be found and connected again (then: identity is its new HELLO)
    bool port_changed = false;  // ... under another port name
    std::string error;          // why not ok
    BoardIdentity identity;
};

struct BatteryReading {
    double bus_mv = 0;       // servo supply voltage, the board's last TELEMETRY
    bool servos_on = false;  // the board drove servos when it was measured (under load)
};

class RigProbe {
public:
    virtual ~RigProbe() = default;
    // Is the board there? If not, find it again (same port, then by USB serial / VID:PID) and
    // connect; never throws.
    virtual BoardCheck check_board() = 0;
    // The board's identity as last seen (without talking to it).
    virtual BoardIdentity board_identity() = 0;
    // The latest servo supply reading; nullopt when the board sends none.
    virtual std::optional<BatteryReading> battery() = 0;
    // Closes and opens the camera again; false (with why) when it cannot be opened.
    virtual bool reopen_camera(std::string& why) = 0;
    // Switches every servo off (nobody drives the robot: a pause, a stop, the end). Never throws.
    virtual void release_servos() noexcept = 0;
};

}  // namespace gl::trainer
