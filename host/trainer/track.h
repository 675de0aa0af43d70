// A tracked trial: the LED positions of gl::vision::PoseStream in arrival order.
#pragma once
#include <string>
#include <vector>
#include "vision/pose_stream.h"

namespace gl::trainer {

using Track = std::vector<vision::PoseSample>;

// Reads a track CSV: header naming t_s, x_mm, y_mm and optionally valid (0/1) and reason (why a
// row is invalid: vision::to_string(SampleReason)), any order; one sample per line (an invalid
// row may leave x_mm and y_mm empty); time must not go backwards. Errors name the file, line
// and column.
Track read_track_csv(const std::string& path);
Track parse_track_csv(const std::string& text, const std::string& source);

// Writes the same format (t_s,x_mm,y_mm,valid,reason).
std::string format_track_csv(const Track& track);

}  // namespace gl::trainer
