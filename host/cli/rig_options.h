// The --robot/--camera/... options shared by train, run-gait and experiment.
#pragma once
#include "command.h"
#include "rig/rig.h"

namespace gl::cli {

inline void add_rig_options(CLI::App* sub, gl::rig::RigSpec& spec) {
    sub->add_option("--robot", spec.robot, "serial port of the board, 'auto', or 'sim'")->capture_default_str();
    sub->add_option("--camera", spec.camera, "/dev/videoN, index, video file, image pattern, or 'sim'")
        ->capture_default_str();
    sub->add_option("--robot-file", spec.robot_file, "robot description (TOML); default: built-in geometry");
    sub->add_option("--arena", spec.arena_file, "arena file (TOML); default: config/arena.toml");
    sub->add_option("--intrinsics", spec.intrinsics_file, "camera intrinsics (OpenCV YAML)");
    sub->add_option("--eeprom", spec.eeprom_file, "sim: EEPROM file of the emulated board");
    sub->add_option("--payload-g", spec.payload_g, "sim: extra payload on the body in grams");
    sub->add_flag("--realtime", spec.realtime, "sim: run the world in real time instead of virtual time");
}

}  // namespace gl::cli
