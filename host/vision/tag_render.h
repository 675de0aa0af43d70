// Printed tag36h11 images from libapriltag's family codes: a 10x10 cell grid (white outer
// border, black border, 6x6 data bits), as the official tag images are laid out.
#pragma once
#include <array>

namespace gl::vision {

using TagCells = std::array<std::array<bool, 10>, 10>;  // [row][col], true = white; row 0 = top

// Throws std::out_of_range for an id the family does not have.
TagCells tag36h11_cells(int id);

}  // namespace gl::vision
