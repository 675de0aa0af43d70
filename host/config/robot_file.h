// Reads a robot description file (TOML): geometry, foot path, servo calibration and limits.
// Starts from gl::default_robot_config() (firmware/core/defaults.h) and overrides what the file
// gives. When the geometry or the stance changes and a leg servo's zero angle is not given, the
// zero angles are re-derived so the centre pulse stays the standing pose (the defaults'
// convention). Errors are ConfigError naming file, line and key. Format: config/robot.toml.
#pragma once
#include <string>
#include <string_view>
#include "core/types.h"

namespace gl::config {

RobotConfig load_robot_file(const std::string& path);
RobotConfig load_robot_text(std::string_view text, const std::string& source);

}  // namespace gl::config
