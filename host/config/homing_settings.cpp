#include "config/homing_settings.h"
#include "config/named_gaits.h"
#include "config/toml_reader.h"

namespace gl::config {

HomingSettings load_homing_settings(std::string_view robot_text, const std::string& source) {
    TomlReader r(source);
    toml::table root = r.parse(robot_text);
    HomingSettings h;
    const toml::table* t = r.table(root, "homing", "");
    if (!t) return h;
    r.reject_unknown_keys(*t, "homing", {"gait", "max_time_s", "max_energy_mj"});
    r.read(*t, "gait", "homing", h.gait);
    if (!find_named_gait(h.gait)) r.fail(t->get("gait"), "homing.gait", "unknown gait '" + h.gait + "'");
    r.read(*t, "max_time_s", "homing", h.max_time_s, 1.0, 3600.0);
    r.read(*t, "max_energy_mj", "homing", h.max_energy_mj, 1.0, 1e9);
    return h;
}

}  // namespace gl::config
