#include "trainer/rng.h"
#include <sstream>
#include <stdexcept>

namespace gl::trainer {

double Rng::uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

std::size_t Rng::index(std::size_t n) {
    if (n == 0) throw std::invalid_argument("Rng::index: empty range");
    // Rejection sampling: draws above the largest multiple of n would bias small indices.
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do x = engine_();
    while (x >= limit);
    return static_cast<std::size_t>(x % n);
}

std::string Rng::state() const {
    std::ostringstream os;
    os << engine_;
    return os.str();
}

Rng Rng::from_state(const std::string& text) {
    Rng r;
    std::istringstream is(text);
    is >> r.engine_;
    if (!is) throw std::invalid_argument("corrupt RNG state text (" + std::to_string(text.size()) + " chars)");
    return r;
}

}  // namespace gl::trainer
