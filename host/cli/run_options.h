// The --robot/--camera/... options shared by train, run-gait and experiment.
#pragma once
#include "command.h"
#include "session/run_setup.h"

namespace gl::cli {

inline void add_run_options(CLI::App* sub, gl::session::RunSpec& run) {
    sub->add_option("--robot", run.robot, "serial port of the board, 'auto', or 'sim'")->capture_default_str();
    sub->add_option("--camera", run.camera, "/dev/videoN, index, video file, image pattern, or 'sim'")->capture_default_str();
    sub->add_option("--robot-file", run.robot_file, "robot description (TOML); default: built-in geometry");
    sub->add_option("--arena", run.arena_file, "arena file (TOML); default: config/arena.toml");
    sub->add_option("--intrinsics", run.intrinsics_file, "camera intrinsics (OpenCV YAML)");
    sub->add_option("--eeprom", run.eeprom_file, "sim: EEPROM file of the emulated board");
    sub->add_option("--payload-g", run.payload_g, "sim: extra payload on the body in grams");
    sub->add_flag("--realtime", run.realtime, "sim: run the world in real time instead of virtual time");
}

}  // namespace gl::cli
