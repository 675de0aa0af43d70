#include "vision/tag_render.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <memory>
#include <stdexcept>
#include <string>

namespace gl::vision {

TagCells tag36h11_cells(int id) {
    static std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(tag36h11_create(), tag36h11_destroy);
    if (id < 0 || uint32_t(id) >= fam->ncodes) throw std::out_of_range("tag36h11 has no id " + std::to_string(id));
    TagCells c{};
    for (auto& row : c) row.fill(false);
    for (int i = 0; i < 10; ++i) c[0][i] = c[9][i] = c[i][0] = c[i][9] = true;  // white quiet zone
    const uint64_t code = fam->codes[id];
    // bit_x/bit_y are cell coordinates from the black border's top-left; bit 0 is the MSB.
    for (uint32_t i = 0; i < fam->nbits; ++i) {
        bool white = (code >> (fam->nbits - 1 - i)) & 1u;
        c[fam->bit_y[i] + 1][fam->bit_x[i] + 1] = white;
    }
    return c;
}

}  // namespace gl::vision
