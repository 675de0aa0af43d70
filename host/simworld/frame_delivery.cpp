#include "simworld/frame_delivery.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gl::simworld {

namespace {
uint64_t delivery_seed(unsigned seed) {
    std::seed_seq s{seed, 0x6c617465u};
    uint32_t out[2];
    s.generate(out, out + 2);
    return (static_cast<uint64_t>(out[0]) << 32) | out[1];
}
bool non_negative(double v) { return std::isfinite(v) && v >= 0; }
}  // namespace

FrameDelivery::FrameDelivery(const FrameDeliveryOptions& options, unsigned seed, double frame_period_s)
    : o_(options), latency_s_(options.latency_s), period_s_(frame_period_s), rng_(delivery_seed(seed)) {
    if (!non_negative(o_.jitter_s) || !non_negative(o_.late_s) || !non_negative(o_.late_probability) ||
        o_.late_probability > 1 || !std::isfinite(o_.latency_s))
        throw std::invalid_argument(
            "SimCameraOptions.delivery: jitter_s and late_s must be >= 0, late_probability in [0, 1], latency_s finite");
    if (latency_s_ < 0) latency_s_ = std::uniform_real_distribution<double>(0.05, 0.15)(rng_);
}

double FrameDelivery::deliver_at(double exposure_s) {
    double delay = latency_s_;
    if (o_.jitter_s > 0)
        delay += std::clamp(std::normal_distribution<double>(0, o_.jitter_s)(rng_), -3 * o_.jitter_s, 3 * o_.jitter_s);
    if (o_.late_probability > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < o_.late_probability)
        delay += o_.late_s;
    last_s_ = std::max(last_s_, exposure_s + std::max(0.0, delay));
    return last_s_;
}

bool FrameDelivery::late(double exposure_s, double delivery_s) const {
    return delivery_s - exposure_s > latency_s_ + 2 * period_s_;
}

}  // namespace gl::simworld
