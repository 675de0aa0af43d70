// The rig: the robot and camera a run uses (`gaitlab train`, `run-gait`, `experiment`), from
// --robot and --camera:
//   --robot PORT --camera DEV|FILE   a real board on a serial port, filmed by a webcam (or a
//                                     recorded video / image sequence);
//   --robot sim  --camera sim        the sim world: the real firmware core in the emulator on a
//                                     pseudo-terminal, driving the MuJoCo twin, filmed by the
//                                     virtual camera and tracked by the same vision pipeline.
// Both give the trainer the same two things: a TrialRobot over the serial link and a PoseStream.
#pragma once
#include <memory>
#include <string>

#include "config/homing_settings.h"
#include "config/sim_faults_config.h"
#include "core/types.h"
#include "trainer/rig_probe.h"
#include "trainer/assistance.h"
#include "trainer/boundary_guard.h"
#include "trainer/robot_interface.h"
#include "trainer/session_clock.h"
#include "vision/pose_stream.h"

namespace gl::simworld {
class SimWorld;
}

namespace gl::rig {

struct RigSpec {
    std::string robot = "sim";           // serial port path, "auto" (find the board by USB VID/PID), or "sim"
    std::string camera = "sim";          // /dev/videoN, index, video file, image pattern, or "sim"
    std::string robot_file;              // robot description TOML; empty: built-in defaults
    std::string arena_file;              // arena TOML; empty: config/arena.toml
    std::string intrinsics_file;         // camera intrinsics YAML (webcams); empty: estimated from tags
    std::string eeprom_file;             // sim: the emulated board's EEPROM file; empty: in memory
    double payload_g = 0;                // sim: extra mass on the body (robustness test)
    unsigned seed = 1;                   // sim: twin and camera noise
    bool realtime = false;               // sim: pace virtual time to the wall clock
    config::SimFaultsConfig sim_faults;  // sim: the faults to inject ([sim.faults], --sim-fault)
    bool experimenter = false;           // sim: the experimenter carries the robot back near the border
};

class Rig {
public:
    explicit Rig(const RigSpec& spec);
    ~Rig();
    trainer::TrialRobot& robot();
    vision::PoseStream& poses();
    // The fault handling's checks and recovery actions (rig/link_probe.h), and the clock a
    // paused session waits on (the steady clock; the sim world's virtual clock).
    trainer::RigProbe& probe();
    trainer::Clock& clock();
    const RobotConfig& robot_config() const { return robot_cfg_; }
    // Who can carry the robot: the sim's experimenter, or on real hardware nobody (a rescue
    // stops the session with SessionStalled naming what is needed).
    // Rescues pause the session once run_session sets the pause (trainer::PausingAssistance).
    trainer::PausingAssistance& assistance();
    trainer::ArenaRect arena() const { return arena_; }
    const config::HomingSettings& homing() const { return homing_; }  // the robot file's [homing]
    std::string describe() const;                                     // one line for logs
    std::string stats() const;  // sim speed figures and the faults injected (empty for real hardware)
    // The sim world behind --robot sim (swap_battery, reopen_camera, ports, stats); null for
    // real hardware and in a build without the sim world.
    simworld::SimWorld* sim_world();
    bool is_sim() const;
    // The sim world's operator puts in a fresh battery (SimWorld::swap_battery); nothing for
    // real hardware.
    void sim_swap_battery();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    RobotConfig robot_cfg_;
    trainer::ArenaRect arena_;
    config::HomingSettings homing_;
};

// config/arena.toml of the source tree (GAITLAB_SOURCE_DIR) unless the file is given.
std::string default_arena_file();

}  // namespace gl::rig
