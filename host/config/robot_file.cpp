#include "config/robot_file.h"
#include <array>
#include "config/session_file.h"
#include "config/toml_reader.h"
#include "core/defaults.h"
#include "core/gait_validation.h"

namespace gl::config {
namespace {

void read_float(const TomlReader& r, const toml::table& t, std::string_view key, const std::string& path, float& out,
                double min, double max) {
    double v = out;
    r.read(t, key, path, v, min, max);
    out = static_cast<float>(v);
}

void read_u16(const TomlReader& r, const toml::table& t, std::string_view key, const std::string& path, uint16_t& out,
              long long min, long long max) {
    int v = out;
    r.read(t, key, path, v, min, max);
    out = static_cast<uint16_t>(v);
}

}  // namespace

RobotConfig load_robot_file(const std::string& path) { return load_robot_text(read_text_file(path), path); }

RobotConfig load_robot_text(std::string_view text, const std::string& source) {
    TomlReader r(source);
    toml::table root = r.parse(text);
    r.reject_unknown_keys(
        root, "", {"robot_id", "max_slew_deg_per_s", "leg", "path", "servo", "homing"});  // homing: homing_settings.h
    RobotConfig cfg = default_robot_config();

    read_u16(r, root, "robot_id", "", cfg.robot_id, 0, 65535);
    read_float(r, root, "max_slew_deg_per_s", "", cfg.max_slew_deg_per_s, 1.0, 100000.0);

    bool shape_changed = false;
    if (const toml::table* leg = r.table(root, "leg", "")) {
        r.reject_unknown_keys(*leg, "leg", {"axis_separation_mm", "crank_mm", "distal_mm", "singularity_margin_deg"});
        read_float(r, *leg, "axis_separation_mm", "leg", cfg.leg.axis_separation_mm, 1.0, 500.0);
        read_float(r, *leg, "crank_mm", "leg", cfg.leg.crank_mm, 1.0, 500.0);
        read_float(r, *leg, "distal_mm", "leg", cfg.leg.distal_mm, 1.0, 500.0);
        read_float(r, *leg, "singularity_margin_deg", "leg", cfg.leg.singularity_margin_deg, 0.0, 44.9);
        shape_changed = true;
    }
    if (const toml::table* p = r.table(root, "path", "")) {
        r.reject_unknown_keys(*p, "path", {"stance_height_mm", "swing_height_mm", "x_offset_mm", "back_amplitude_deg"});
        read_float(r, *p, "stance_height_mm", "path", cfg.path.stance_height_mm, 0.1, 1000.0);
        read_float(r, *p, "swing_height_mm", "path", cfg.path.swing_height_mm, 0.0, 1000.0);
        read_float(r, *p, "x_offset_mm", "path", cfg.path.x_offset_mm, -1000.0, 1000.0);
        read_float(r, *p, "back_amplitude_deg", "path", cfg.path.back_amplitude_deg, 0.0, 90.0);
        shape_changed = true;
    }
    if (!validate_geometry(cfg.leg, cfg.path)) {
        const toml::node* where = root.get("leg") ? root.get("leg") : root.get("path");
        r.fail(where, where == root.get("leg") ? "leg" : "path",
               "geometry rejected: the standing foot or the swing apex is unreachable, or a length/height is "
               "out of range (swing height must be below the stance height)");
    }

    // Zero angles given explicitly in the file win over the re-derived standing pose.
    std::array<bool, hal::kServoCount> zero_given{};
    std::array<const toml::node*, hal::kServoCount> servo_node{};
    if (const toml::node* sn = root.get("servo")) {
        const toml::array* arr = sn->as_array();
        if (!arr) r.fail(sn, "servo", "must be an array of tables ([[servo]] with a channel key)");
        for (std::size_t i = 0; i < arr->size(); ++i) {
            const std::string path = "servo[" + std::to_string(i) + "]";
            const toml::table* t = (*arr)[i].as_table();
            if (!t) r.fail(&(*arr)[i], path, "must be a table");
            r.reject_unknown_keys(
                *t, path, {"channel", "centre_us", "direction", "us_per_rad", "zero_angle_rad", "min_us", "max_us"});
            int ch = -1;
            if (!t->get("channel"))
                r.fail(t, path + ".channel", "missing (0..8: leg i front = 2i, rear = 2i+1, back = 8)");
            r.read(*t, "channel", path, ch, 0, hal::kServoCount - 1);
            if (servo_node[ch]) r.fail(t, path + ".channel", "channel " + std::to_string(ch) + " given twice");
            servo_node[ch] = t;
            ServoCalibration& s = cfg.servo[ch];
            read_u16(r, *t, "centre_us", path, s.centre_us, 500, 2500);
            int dir = s.direction;
            r.read(*t, "direction", path, dir, -1, 1);
            if (dir == 0) r.fail(t->get("direction"), path + ".direction", "must be +1 or -1");
            s.direction = static_cast<int8_t>(dir);
            read_float(r, *t, "us_per_rad", path, s.us_per_rad, 1.0, 10000.0);
            if (t->get("zero_angle_rad")) {
                read_float(r, *t, "zero_angle_rad", path, s.zero_angle_rad, -7.0, 7.0);
                zero_given[ch] = true;
            }
            read_u16(r, *t, "min_us", path, s.min_us, 500, 2500);
            read_u16(r, *t, "max_us", path, s.max_us, 500, 2500);
        }
    }

    if (shape_changed) {
        RobotConfig derived = cfg;
        if (!set_standing_zero_angles(derived))
            r.fail(root.get("path") ? root.get("path") : root.get("leg"), "path",
                   "standing foot unreachable by the IK");
        for (uint8_t ch = 0; ch + 1 < hal::kServoCount; ++ch)  // leg servos only; the back stays flat
            if (!zero_given[ch]) cfg.servo[ch].zero_angle_rad = derived.servo[ch].zero_angle_rad;
    }
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        if (!validate_servo_calibration(cfg.servo[ch]))
            r.fail(servo_node[ch], "servo channel " + std::to_string(ch),
                   "calibration rejected: need 500 <= min_us < max_us <= 2500 and centre_us within [min_us, max_us]");
    }
    return cfg;
}

}  // namespace gl::config
