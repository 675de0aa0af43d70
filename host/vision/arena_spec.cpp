#include "vision/arena_spec.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

namespace gl::vision {

std::array<std::array<double, 2>, 4> TagSpec::corners() const {
    // Viewed from above (z towards the camera) the printed tag's right is +x and its top +y.
    const double h = size_mm / 2;
    return {{{x_mm - h, y_mm - h}, {x_mm + h, y_mm - h}, {x_mm + h, y_mm + h}, {x_mm - h, y_mm + h}}};
}

const TagSpec* ArenaSpec::find_tag(int id) const {
    for (const auto& t : tags)
        if (t.id == id) return &t;
    return nullptr;
}

ArenaSpec ArenaSpec::default_arena() {
    ArenaSpec a;
    // Tags just outside the corners so the robot never covers them.
    a.tags = {{0, -30, -30, 40}, {1, 630, -30, 40}, {2, 630, 430, 40}, {3, -30, 430, 40}};
    return a;
}

namespace {

std::string where(const std::string& src, const toml::source_region& r, const std::string& key) {
    std::ostringstream s;
    s << src << ":" << r.begin.line << ": key '" << key << "'";
    return s.str();
}

double get_number(const toml::table& t, const std::string& key, const std::string& src, const std::string& prefix,
                  bool required, double fallback) {
    const toml::node* n = t.get(key);
    if (!n) {
        if (required)
            throw std::runtime_error(src + ":" + std::to_string(t.source().begin.line) + ": missing key '" + prefix +
                                     key + "'");
        return fallback;
    }
    std::optional<double> v = n->value<double>();
    if (!v || !std::isfinite(*v))
        throw std::runtime_error(where(src, n->source(), prefix + key) + " must be a finite number");
    return *v;
}

void require_positive(double v, const toml::table& t, const std::string& key, const std::string& src,
                      const std::string& prefix) {
    if (!(v > 0)) {
        const toml::node* n = t.get(key);
        throw std::runtime_error(where(src, n ? n->source() : t.source(), prefix + key) + " must be > 0, got " +
                                 std::to_string(v));
    }
}

}  // namespace

ArenaSpec parse_arena(const std::string& text, const std::string& src) {
    toml::table root;
    try {
        root = toml::parse(text, src);
    } catch (const toml::parse_error& e) {
        std::ostringstream s;
        s << src << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
        throw std::runtime_error(s.str());
    }
    ArenaSpec a;
    a.width_mm = get_number(root, "width_mm", src, "", true, 0);
    a.length_mm = get_number(root, "length_mm", src, "", true, 0);
    a.led_height_mm = get_number(root, "led_height_mm", src, "", true, 0);
    require_positive(a.width_mm, root, "width_mm", src, "");
    require_positive(a.length_mm, root, "length_mm", src, "");
    if (a.led_height_mm < 0)
        throw std::runtime_error(where(src, root.get("led_height_mm")->source(), "led_height_mm") + " must be >= 0");
    if (const toml::node* f = root.get("family")) {
        auto s = f->value<std::string>();
        if (!s) throw std::runtime_error(where(src, f->source(), "family") + " must be a string");
        if (*s != "tag36h11")
            throw std::runtime_error(where(src, f->source(), "family") + ": only tag36h11 is supported, got '" + *s +
                                     "'");
        a.family = *s;
    }
    const toml::node* tags = root.get("tags");
    if (!tags) throw std::runtime_error(src + ": missing [[tags]] entries");
    const toml::array* arr = tags->as_array();
    if (!arr) throw std::runtime_error(where(src, tags->source(), "tags") + " must be an array of tables ([[tags]])");
    std::set<int> seen;
    for (size_t i = 0; i < arr->size(); ++i) {
        const toml::table* t = (*arr)[i].as_table();
        std::string prefix = "tags[" + std::to_string(i) + "].";
        if (!t)
            throw std::runtime_error(where(src, (*arr)[i].source(), "tags[" + std::to_string(i) + "]") +
                                     " must be a table");
        TagSpec tag;
        const toml::node* idn = t->get("id");
        if (!idn)
            throw std::runtime_error(src + ":" + std::to_string(t->source().begin.line) + ": missing key '" + prefix +
                                     "id'");
        auto id = idn->value<int64_t>();
        if (!id || *id < 0 || *id >= 587)
            throw std::runtime_error(where(src, idn->source(), prefix + "id") +
                                     " must be an integer tag36h11 id in [0, 586]");
        if (!seen.insert(int(*id)).second)
            throw std::runtime_error(where(src, idn->source(), prefix + "id") + ": duplicate tag id " +
                                     std::to_string(*id));
        tag.id = int(*id);
        tag.x_mm = get_number(*t, "x_mm", src, prefix, true, 0);
        tag.y_mm = get_number(*t, "y_mm", src, prefix, true, 0);
        tag.size_mm = get_number(*t, "size_mm", src, prefix, true, 0);
        require_positive(tag.size_mm, *t, "size_mm", src, prefix);
        a.tags.push_back(tag);
    }
    if (a.tags.empty()) throw std::runtime_error(src + ": [[tags]] is empty; at least 2 tags are needed");
    return a;
}

ArenaSpec load_arena(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read arena file '" + path + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_arena(ss.str(), path);
}

std::string arena_to_toml(const ArenaSpec& a) {
    std::ostringstream s;
    s.precision(10);
    s << "width_mm = " << a.width_mm << "\nlength_mm = " << a.length_mm << "\nled_height_mm = " << a.led_height_mm
      << "\nfamily = \"" << a.family << "\"\n";
    for (const auto& t : a.tags)
        s << "\n[[tags]]\nid = " << t.id << "\nx_mm = " << t.x_mm << "\ny_mm = " << t.y_mm
          << "\nsize_mm = " << t.size_mm << "\n";
    return s.str();
}

}  // namespace gl::vision
