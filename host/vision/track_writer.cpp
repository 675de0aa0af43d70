#include "vision/track_writer.h"

#include <cstdio>
#include <stdexcept>

namespace gl::vision {

TrackWriter::TrackWriter(const std::string& path) : path_(path), out_(path) {
    if (!out_) throw std::runtime_error("cannot write track file '" + path + "'");
    out_ << "t_s,x_mm,y_mm,valid,reason\n";
}

void TrackWriter::write(const PoseSample& s) {
    char buf[96];
    if (s.valid) std::snprintf(buf, sizeof buf, "%.6f,%.3f,%.3f,1,ok\n", s.t_s, s.x_mm, s.y_mm);
    else std::snprintf(buf, sizeof buf, "%.6f,,,0,%s\n", s.t_s, to_string(s.reason));
    out_ << buf;
    ++rows_;
    if (!out_) throw std::runtime_error("write error on track file '" + path_ + "'");
}

void TrackWriter::close() {
    out_.close();
    if (out_.fail()) throw std::runtime_error("cannot finish track file '" + path_ + "'");
}

}  // namespace gl::vision
