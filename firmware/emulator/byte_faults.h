// Byte-level line faults for tests: each byte crossing the emulated wire may be dropped or
// corrupted (XOR with a random non-zero value) with a given probability, from a seeded RNG so
// a failing run can be replayed.
#pragma once
#include <cstdint>
#include <random>

namespace gl::emu {

struct ByteFaultConfig {
    double drop_probability = 0.0;
    double corrupt_probability = 0.0;
    uint64_t seed = 1;
};

class ByteFaults {
public:
    explicit ByteFaults(const ByteFaultConfig& cfg = {}) { configure(cfg); }
    void configure(const ByteFaultConfig& cfg) {
        cfg_ = cfg;
        rng_.seed(cfg.seed);
    }
    bool active() const { return cfg_.drop_probability > 0.0 || cfg_.corrupt_probability > 0.0; }
    // Returns false when the byte is lost; may change it in place.
    bool pass(uint8_t& byte) {
        if (!active()) return true;
        if (uniform_(rng_) < cfg_.drop_probability) {
            ++dropped_;
            return false;
        }
        if (uniform_(rng_) < cfg_.corrupt_probability) {
            byte ^= static_cast<uint8_t>(1 + rng_() % 255);
            ++corrupted_;
        }
        return true;
    }
    uint64_t dropped() const { return dropped_; }
    uint64_t corrupted() const { return corrupted_; }

private:
    ByteFaultConfig cfg_;
    std::mt19937_64 rng_;
    std::uniform_real_distribution<double> uniform_{0.0, 1.0};
    uint64_t dropped_ = 0;
    uint64_t corrupted_ = 0;
};

}  // namespace gl::emu
