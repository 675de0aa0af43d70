// The robot file's [homing] table: how the robot walks itself back to a start zone between
// trials (host/trainer/homing.h). The gait is a named gait (host/config/named_gaits.h) that walks
// reliably; the budget bounds one homing walk. Errors are ConfigError naming file, line and key.
//   [homing]
//   gait = "trot"
//   max_time_s = 60          # robot time of one homing walk
//   max_energy_mj = 200000
#pragma once
#include <string>
#include <string_view>

namespace gl::config {

struct HomingSettings {
    std::string gait = "trot";  // in the twin: 25-34 mm per cycle, forward and backward alike
    double max_time_s = 60;
    double max_energy_mj = 200000;  // about six trials of the trot in the twin
};

// The [homing] table of a robot file's text (defaults when the table is absent).
HomingSettings load_homing_settings(std::string_view robot_text, const std::string& source);

}  // namespace gl::config
