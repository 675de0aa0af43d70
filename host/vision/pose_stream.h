// The interface between the vision pipeline and the trainer: a stream of LED floor positions
// in the arena frame (origin at a corner, x along the 600 mm side, y along the 400 mm side).
// Implemented by the webcam/file/virtual-camera tracking pipeline and, in tests, by recorded
// or generated tracks; the trial runner consumes only this.
#pragma once

namespace gl::vision {

struct PoseSample {
    double t_s = 0;   // capture time in the source's time base (seconds)
    double x_mm = 0;  // LED projected straight down onto the floor, arena frame
    double y_mm = 0;
    bool valid = false;  // false while the tracker is lost (x/y then meaningless)
};

class PoseStream {
public:
    virtual ~PoseStream() = default;
    // Waits up to timeout_s (in the source's time base) for the next sample. Returns false on
    // timeout or when the stream has ended (a file played to its end, a camera unplugged).
    virtual bool next(PoseSample& out, double timeout_s) = 0;
    // Drops samples buffered so far, so a trial starts with fresh positions.
    virtual void flush() = 0;
};

}  // namespace gl::vision
