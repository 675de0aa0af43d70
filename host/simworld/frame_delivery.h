// When the sim world's camera frames reach the host. A webcam hands a frame over 50-150 ms after
// its exposure (sensor readout, compression, USB, the driver), with a few ms of jitter, in
// order; now and then a frame is held up (a USB hiccup) and the frames behind it wait. The pose
// queue keeps every tracked frame until its delivery time and stamps the sample with it, as a
// host stamps a webcam frame when it receives it. The draws come from the world's seed, one per
// frame in frame order, so a lock-step session stays the same for a seed.
//
// Threads: deliver_at() from the vision side (the pose queue's push() and skip(), under its
// lock); the rest is fixed at construction.
#pragma once
#include <random>

namespace gl::simworld {

struct FrameDeliveryOptions {
    double latency_s = 0;         // delivery delay after exposure; < 0: drawn per session, 50-150 ms
    double jitter_s = 0;          // sigma of each frame's delay around it (cut at 3 sigma)
    double late_probability = 0;  // per frame: held up by late_s more (the frames behind it wait)
    double late_s = 0.2;
};

class FrameDelivery {
public:
    // Throws std::invalid_argument on negative or non-finite jitter, late_s or probability.
    FrameDelivery(const FrameDeliveryOptions& options, unsigned seed, double frame_period_s);
    // The delivery time of the next frame, exposed at exposure_s (frames come in order): never
    // before the previous frame's.
    double deliver_at(double exposure_s);
    // A frame delivered more than two frame periods after exposure + latency_s().
    bool late(double exposure_s, double delivery_s) const;
    double latency_s() const { return latency_s_; }
    double frame_period_s() const { return period_s_; }

private:
    FrameDeliveryOptions o_;
    double latency_s_;
    double period_s_;
    std::mt19937_64 rng_;
    double last_s_ = -1e300;
};

}  // namespace gl::simworld
