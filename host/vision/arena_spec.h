// The arena description (config/arena.toml): its size, the LED height above the floor and the
// AprilTags laid flat on it. Arena frame: origin at a corner, x along the 600 mm side, y along
// the 400 mm side, z up. Tags lie flat with the top edge of the printed tag facing +y.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace gl::vision {

struct TagSpec {
    int id = 0;
    double x_mm = 0;  // tag centre on the floor
    double y_mm = 0;
    double size_mm = 0;  // edge of the black square
    // Corners of the black square on the floor, in the order libapriltag reports a detection's
    // p[0..3]: tag coordinates (-1,1), (1,1), (1,-1), (-1,-1), i.e. bottom-left, bottom-right,
    // top-right, top-left of the printed tag.
    std::array<std::array<double, 2>, 4> corners() const;
};

struct ArenaSpec {
    double width_mm = 400;   // along y
    double length_mm = 600;  // along x
    double led_height_mm = 50;
    std::string family = "tag36h11";
    std::vector<TagSpec> tags;

    const TagSpec* find_tag(int id) const;
    // The default arena: 600 x 400 mm, LED at 50 mm, four 40 mm tags just outside the corners.
    static ArenaSpec default_arena();
};

// Parses an arena TOML file; throws std::runtime_error naming file, line and key on bad input.
ArenaSpec load_arena(const std::string& path);
// Parses arena TOML text; `source_name` is used in error messages.
ArenaSpec parse_arena(const std::string& toml_text, const std::string& source_name);
std::string arena_to_toml(const ArenaSpec& arena);

}  // namespace gl::vision
