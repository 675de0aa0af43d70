#include "trainer/boundary_guard.h"
#include <algorithm>
#include "trainer/plain_number.h"

namespace gl::trainer {

double border_distance_mm(const ArenaRect& a, double x_mm, double y_mm) {
    return std::min({x_mm, a.length_mm - x_mm, y_mm, a.width_mm - y_mm});
}

std::string nearest_side(const ArenaRect& a, double x_mm, double y_mm) {
    const double d[4] = {x_mm, a.length_mm - x_mm, y_mm, a.width_mm - y_mm};
    const std::string names[4] = {"x = 0", "x = " + plain_number(a.length_mm), "y = 0",
                                  "y = " + plain_number(a.width_mm)};
    int k = 0;
    for (int i = 1; i < 4; ++i)
        if (d[i] < d[k]) k = i;
    return names[k];
}

}  // namespace gl::trainer
