// The faults the sim world injects (SimWorldOptions::faults), so that an unattended session's
// handling of them is tested without hardware. Every fault shows itself to the host only through
// the channels real hardware uses: the bus voltage in TELEMETRY and the firmware's own
// low-battery EVENT, camera frames that stop or a capture that fails, garbled bytes, a board that
// resets and says why in its HELLO, a port that goes away and comes back under another name,
// a servo drawing stall current, a robot that falls. Default: no faults (the ideal supply of
// today, a clean wire, a camera that never fails).
//
// A fault that happens at moments (camera stop, camera gone, board reset, replug, jam, push) is
// given by FaultTimes: board times in seconds since start(), and/or a rate per hour of board time
// (a Poisson process, from the world's seed: the same seed gives the same moments). What
// happened, and when, is in SimStats (counters and the `faults` list). docs/simworld.md,
// "Faults", has the table.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/hal.h"
#include "twin/battery.h"

namespace gl::simworld {

struct FaultTimes {
    std::vector<double> at_s;  // board times (s since start()), any order
    double per_hour = 0;       // and at random, this many per hour of board time on average
    bool any() const { return !at_s.empty() || per_hour > 0; }
};

struct SimFaultOptions {
    // The servo battery (twin::BatterySpec: 4 x AA NiMH; capacity_mah 0 = the ideal supply). The
    // firmware's low-battery EVENT (bus < 4.3 V for 200 ms during a trial) comes from its sag.
    // SimWorld::swap_battery() puts in a fresh pack.
    twin::BatterySpec battery;
    // The board's 5 V taken from the pack (an Arduino fed on its 5V pin) instead of the USB
    // cable: the board then browns out (resets, HELLO reset cause brown_out) while the pack's
    // terminal voltage is below brownout_v (ATmega328P BODLEVEL fuse; the Uno's 2.7 V), starting
    // again 0.1 V above it, and a battery swap power-cycles it (HELLO power_on).
    bool board_on_pack = false;
    double brownout_v = 2.7;

    // The camera stops delivering frames for camera_stop_s, then resumes by itself.
    FaultTimes camera_stop;
    double camera_stop_s = 5;
    // The camera is gone: the capture fails (the PoseStream's next() returns false at once,
    // SimWorld::camera_failed()) until the host reopens it (SimWorld::reopen_camera()), which
    // succeeds once camera_gone_s have passed (a webcam re-enumerating on the USB).
    FaultTimes camera_gone;
    double camera_gone_s = 0;
    // (Lost LED in single frames: SimCameraOptions::dropout_probability.)

    // Line noise, per byte on the wire, each direction on its own.
    double to_board_drop = 0, to_board_corrupt = 0;  // host -> board
    double to_host_drop = 0, to_host_corrupt = 0;    // board -> host

    // The board resets (the firmware restarts; its HELLO reset cause is reset_cause, watchdog or
    // external). A board without power at that moment is not reset again.
    FaultTimes board_reset;
    hal::ResetCause reset_cause = hal::ResetCause::watchdog;
    // The USB cable is pulled and put back: the port (pty) goes away at once, a new one appears
    // under another path replug_gap_s later (SimWorld::port_path(), ports()); a board powered
    // from the USB restarts then (HELLO power_on).
    FaultTimes replug;
    double replug_gap_s = 1.0;

    // A servo jams (twin::Twin::jam_servo: its joint held, stall current while its pulse asks for
    // another angle), for jam_s (0: for good).
    FaultTimes jam;
    int jam_channel = 2;  // LF front motor
    double jam_s = 0;

    // A sideways push on the body, towards the robot's left: push_ns (N s) over 50 ms. 0.4 N s
    // knocks the standing robot over (0.2 N s does not; twin tests).
    FaultTimes push;
    double push_ns = 0.4;
};

// What SimStats::faults records: every fault injected and every operator action, with its board
// time and one figure.
enum class FaultKind : uint8_t {
    battery_swap,   // value: the pack's state of charge before the swap
    brownout,       // the board lost its supply; value: the pack's terminal voltage
    board_reset,    // a scheduled reset; value: the hal::ResetCause
    unplug,         // the port went away
    replug,         // a new port appeared
    camera_stop,    // value: the stop's duration (s)
    camera_gone,    // value: the earliest reopen time (board s)
    camera_reopen,  // the host reopened the capture
    jam,            // value: the channel
    unjam,          // value: the channel
    push,           // value: the impulse (N s)
};
const char* fault_kind_name(FaultKind kind);  // "battery_swap", ...

struct FaultEvent {
    FaultKind kind;
    double t_s = 0;  // board time
    double value = 0;
};

}  // namespace gl::simworld
