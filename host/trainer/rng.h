// The GA's random source: std::mt19937_64 with its full state serialisable as text, so the
// journal can store it and a resumed session draws exactly the numbers an uninterrupted one
// would. Draws are converted by hand (not std::uniform_*_distribution, whose algorithms are
// implementation-defined) so a journal stays reproducible across standard libraries.
#pragma once
#include <cstdint>
#include <random>
#include <string>

namespace gl::trainer {

class Rng {
public:
    explicit Rng(uint64_t seed = 1) : engine_(seed) {}

    double uniform01();                    // [0, 1), 53 random bits
    double uniform(double lo, double hi);  // [lo, hi)
    std::size_t index(std::size_t n);      // [0, n), n > 0, unbiased

    std::string state() const;                       // operator<< text of the engine
    static Rng from_state(const std::string& text);  // throws std::invalid_argument on bad text

private:
    std::mt19937_64 engine_;
};

}  // namespace gl::trainer
