#include "rig/rig_setup.h"
#include <boost/crc.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace gl::rig {

using nlohmann::json;

json file_stamp(const std::string& path) {
    if (path.empty()) return nullptr;
    const std::string abs = std::filesystem::absolute(path).lexically_normal().string();
    std::ifstream in(path, std::ios::binary);
    if (!in) return json{{"path", abs}, {"missing", true}};
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    boost::crc_32_type crc;
    crc.process_bytes(bytes.data(), bytes.size());
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(crc.checksum()));
    return json{{"path", abs}, {"size", bytes.size()}, {"crc32", hex}};
}

json setup_json(const RigSpec& spec, const trainer::BoardIdentity& b) {
    json j;
    j["robot"] = spec.robot;
    j["camera"] = spec.camera;
    j["robot_file"] = file_stamp(spec.robot_file);
    j["arena_file"] = file_stamp(spec.arena_file.empty() ? default_arena_file() : spec.arena_file);
    j["arena_file_given"] = !spec.arena_file.empty();
    j["intrinsics_file"] = file_stamp(spec.intrinsics_file);
    j["eeprom_file"] =
        spec.eeprom_file.empty() ? json(nullptr) : json(std::filesystem::absolute(spec.eeprom_file).string());
    j["payload_g"] = spec.payload_g;
    j["realtime"] = spec.realtime;
    j["board"] = {{"port", b.port},
                  {"robot_id", b.robot_id},
                  {"boot_counter", b.boot_counter},
                  {"fw_version", b.fw_version},
                  {"reset_cause", b.reset_cause},
                  {"usb_serial", b.usb_serial},
                  {"usb_vid", b.usb_vid},
                  {"usb_pid", b.usb_pid}};
    return j;
}

std::optional<json> last_setup(const trainer::Journal& journal) {
    auto starts = journal.events("session_start");
    for (auto it = starts.rbegin(); it != starts.rend(); ++it) {
        json d = json::parse(it->detail_json, nullptr, false);
        if (!d.is_discarded() && d.contains("robot")) return d;
    }
    return std::nullopt;
}

namespace {
std::string stamp_path(const json& setup, const char* key) {
    if (!setup.contains(key) || !setup[key].is_object()) return "";
    return setup[key].value("path", std::string());
}
}  // namespace

RigSpec restore_spec(const json& setup, const RigSpec& given, const std::set<std::string>& given_options) {
    RigSpec s = given;
    auto keep = [&](const char* opt) { return given_options.contains(opt); };
    if (!keep("robot")) s.robot = setup.value("robot", s.robot);
    if (!keep("camera")) s.camera = setup.value("camera", s.camera);
    if (!keep("robot-file")) s.robot_file = stamp_path(setup, "robot_file");
    if (!keep("arena") && setup.value("arena_file_given", false)) s.arena_file = stamp_path(setup, "arena_file");
    if (!keep("intrinsics")) s.intrinsics_file = stamp_path(setup, "intrinsics_file");
    if (!keep("eeprom") && setup.contains("eeprom_file") && setup["eeprom_file"].is_string())
        s.eeprom_file = setup["eeprom_file"];
    if (!keep("payload-g")) s.payload_g = setup.value("payload_g", s.payload_g);
    if (!keep("realtime")) s.realtime = setup.value("realtime", s.realtime);
    return s;
}

std::vector<std::string> setup_changes(const json& then, const json& now) {
    std::vector<std::string> out;
    for (const char* key : {"robot_file", "arena_file", "intrinsics_file"}) {
        const json a = then.value(key, json(nullptr)), b = now.value(key, json(nullptr));
        const std::string what = std::string(key) == "robot_file"   ? "robot file"
                                 : std::string(key) == "arena_file" ? "arena file"
                                                                    : "intrinsics file";
        if (a.is_null() && b.is_null()) continue;
        if (a.is_null() || b.is_null()) {
            out.push_back(what + ": " +
                          (a.is_null() ? "none then, " + b.value("path", std::string()) + " now"
                                       : a.value("path", std::string()) + " then, none now"));
            continue;
        }
        const std::string pa = a.value("path", std::string()), pb = b.value("path", std::string());
        if (pa != pb) out.push_back(what + ": " + pa + " then, " + pb + " now");
        else if (b.value("missing", false)) out.push_back(what + " " + pa + " is gone");
        else if (a.value("crc32", std::string()) != b.value("crc32", std::string()))
            out.push_back(what + " " + pa + " changed since the session started (CRC-32 " +
                          a.value("crc32", std::string("?")) + ", now " + b.value("crc32", std::string("?")) + ")");
    }
    const json ba = then.value("board", json::object()), bb = now.value("board", json::object());
    const int ida = ba.value("robot_id", -1), idb = bb.value("robot_id", -1);
    const std::string sa = ba.value("usb_serial", std::string()), sb = bb.value("usb_serial", std::string());
    if ((ida >= 0 && idb >= 0 && ida != idb) || (!sa.empty() && !sb.empty() && sa != sb))
        out.push_back("another board: robot id " + std::to_string(ida) + " serial '" + sa + "' then, robot id " +
                      std::to_string(idb) + " serial '" + sb + "' now");
    return out;
}

}  // namespace gl::rig
