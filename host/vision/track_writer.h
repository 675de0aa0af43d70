// The track CSV the trainer and plots read: header `t_s,x_mm,y_mm,valid,reason`, one row per
// frame. valid = 0 while the LED is not seen (x, y then empty); reason says why
// (vision::to_string(SampleReason): not_found, occluded, rejected_static, ambiguous,
// camera_gap), ok on a valid row.
#pragma once
#include <fstream>
#include <string>

#include "vision/pose_stream.h"

namespace gl::vision {

class TrackWriter {
public:
    explicit TrackWriter(const std::string& path);  // throws naming the path if it cannot write
    void write(const PoseSample& s);
    void close();
    int rows() const { return rows_; }

private:
    std::string path_;
    std::ofstream out_;
    int rows_ = 0;
};

}  // namespace gl::vision
