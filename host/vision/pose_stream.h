// The interface between the vision pipeline and the trainer: a stream of LED floor positions
// in the arena frame (origin at a corner, x along the 600 mm side, y along the 400 mm side).
// Implemented by the webcam/file/virtual-camera tracking pipeline and, in tests, by recorded
// or generated tracks; the trial runner consumes only this.
#pragma once
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string_view>

namespace gl::vision {

// Why a sample is invalid (ok for a valid one).
enum class SampleReason : uint8_t {
    ok,
    not_found,        // no spot that looks like the LED (lost, or never locked)
    occluded,         // the LED was tracked in the previous frames and is missing now
    rejected_static,  // the only candidates sat on static features (tags, learned reflections)
    ambiguous,        // more than one spot fits, or the LED merged with another bright spot
    camera_gap,       // the camera delivered no frame for this slot
};
// Header only: the trainer consumes this file without linking the vision library.
inline const char* to_string(SampleReason r) {
    switch (r) {
    case SampleReason::ok: return "ok";
    case SampleReason::not_found: return "not_found";
    case SampleReason::occluded: return "occluded";
    case SampleReason::rejected_static: return "rejected_static";
    case SampleReason::ambiguous: return "ambiguous";
    case SampleReason::camera_gap: return "camera_gap";
    }
    return "?";
}
// The inverse of to_string; false for an unknown word.
inline bool parse_sample_reason(std::string_view s, SampleReason& out) {
    for (SampleReason r : {SampleReason::ok, SampleReason::not_found, SampleReason::occluded,
                           SampleReason::rejected_static, SampleReason::ambiguous, SampleReason::camera_gap})
        if (s == to_string(r)) {
            out = r;
            return true;
        }
    return false;
}

struct PoseSample {
    double t_s = 0;   // capture time in the source's time base (seconds)
    double x_mm = 0;  // LED projected straight down onto the floor, arena frame
    double y_mm = 0;
    bool valid = false;                             // false while the tracker is lost (x/y then meaningless)
    SampleReason reason = SampleReason::not_found;  // why it is invalid (not read when valid)
    float confidence = 0;                           // 0..1: how well the spot matches the LED's model
};

// Frames the camera did not deliver, or delivered late, since the stream was made (a reopened
// camera keeps counting). dropped: frames that never reached the tracker (gaps in the camera's
// frame numbers, a stopped camera's missing frames, frames a full queue discarded). late:
// frames that reached the tracker more than two frame periods after they were due.
struct FrameCounts {
    int64_t dropped = 0;
    int64_t late = 0;
};

class PoseStream {
public:
    virtual ~PoseStream() = default;
    // Waits up to timeout_s (in the source's time base) for the next sample. Returns false on
    // timeout or when the stream has ended (a file played to its end, a camera unplugged).
    virtual bool next(PoseSample& out, double timeout_s) = 0;
    // Drops samples buffered so far, so a trial starts with fresh positions.
    virtual void flush() = 0;
    virtual FrameCounts frame_counts() const { return {}; }
    // The current time in the samples' time base (a sample's t_s is when its frame reached the
    // host), or NaN when the stream has no clock (a file played as fast as it is read).
    virtual double now_s() const { return NAN; }
};

}  // namespace gl::vision
