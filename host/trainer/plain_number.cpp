#include "trainer/plain_number.h"
#include <cmath>
#include <cstdio>

namespace gl::trainer {

std::string plain_number(double x, int significant) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    if (x == 0) return "0";
    // Decimals needed for `significant` digits at this magnitude, capped so tiny values stay sane.
    int magnitude = static_cast<int>(std::floor(std::log10(std::fabs(x))));
    int decimals = significant - 1 - magnitude;
    if (decimals < 0) decimals = 0;
    if (decimals > 15) decimals = 15;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    std::string s = buf;
    if (s.find('.') != std::string::npos) {
        while (!s.empty() && s.back() == '0') s.pop_back();
        if (!s.empty() && s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    return s;
}

}  // namespace gl::trainer
