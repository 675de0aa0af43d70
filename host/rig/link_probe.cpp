#include "rig/link_probe.h"
#include <filesystem>

namespace gl::rig {

namespace {
std::string canonical(const std::string& p) {
    std::error_code ec;
    auto c = std::filesystem::canonical(p, ec);
    return ec ? p : c.string();
}
}  // namespace

LinkProbe::LinkProbe(link::Client& client, LinkTrialRobot& robot, LinkProbeOptions opts)
    : client_(client), robot_(robot), opts_(std::move(opts)) {
    if (!opts_.list_ports) opts_.list_ports = [] { return link::list_ports(); };
    learn_port();
}

void LinkProbe::learn_port() {
    id_.port = client_.port();
    const std::string want = canonical(id_.port);
    try {
        for (const auto& p : opts_.list_ports())
            if (p.path == id_.port || canonical(p.path) == want) {
                if (!p.serial.empty()) id_.usb_serial = p.serial;
                if (p.usb_vid >= 0) id_.usb_vid = p.usb_vid;
                if (p.usb_pid >= 0) id_.usb_pid = p.usb_pid;
            }
    } catch (const std::exception&) {
        // No port listing (no libserialport backend): the board can still be reconnected by name.
    }
}

trainer::BoardIdentity LinkProbe::board_identity() {
    try {
        proto::HelloBody h = client_.hello();
        id_.robot_id = h.robot_id;
        id_.boot_counter = h.boot_counter;
        id_.fw_version = h.fw_version;
        id_.reset_cause = proto::reset_cause_name(h.reset_cause);
    } catch (const std::exception&) {
        // Not connected: the identity as last seen.
    }
    id_.port = client_.port();
    id_.resets_seen = static_cast<long>(client_.resets_seen());  // counted over reconnects
    return id_;
}

bool LinkProbe::try_connect(std::string& why) {
    try {
        client_.connect();
        robot_.upload_robot();
        return true;
    } catch (const std::exception& e) {
        why = e.what();
        return false;
    }
}

trainer::BoardCheck LinkProbe::check_board() {
    trainer::BoardCheck b;
    if (client_.connected()) {
        try {
            client_.ping();
            b.ok = true;
            b.identity = board_identity();
            return b;
        } catch (const std::exception& e) {
            b.error = e.what();
        }
    }
    std::string why;
    const std::string old_port = client_.port();
    if (std::filesystem::exists(old_port) && try_connect(why)) {
        b.ok = b.reconnected = true;
    } else {
        std::vector<link::PortInfo> ports;
        try {
            ports = opts_.list_ports();
        } catch (const std::exception& e) {
            why += std::string(why.empty() ? "" : "; ") + e.what();
        }
        auto found = link::refind_board_port(ports, id_.usb_serial, id_.usb_vid, id_.usb_pid);
        if (found && *found != old_port) {
            client_.set_port(*found);
            if (try_connect(why)) {
                b.ok = b.reconnected = b.port_changed = true;
            } else client_.set_port(old_port);
        }
        if (!b.ok) {
            b.error = "no board on " + old_port + (std::filesystem::exists(old_port) ? "" : " (gone)") +
                      (id_.usb_serial.empty() ? std::string(" and no USB serial to search for")
                                              : " and none with USB serial " + id_.usb_serial) +
                      (why.empty() ? "" : ": " + why);
            return b;
        }
    }
    b.identity = board_identity();
    return b;
}

std::optional<trainer::BatteryReading> LinkProbe::battery() {
    if (!client_.connected()) return std::nullopt;
    auto t = client_.last_telemetry();
    if (!t || t->bus_mv == 0) return std::nullopt;
    trainer::BatteryReading r;
    r.bus_mv = t->bus_mv;
    for (std::size_t ch = 0; ch < proto::kServoChannels; ++ch) r.servos_on = r.servos_on || t->servo_us[ch] != 0;
    return r;
}

bool LinkProbe::reopen_camera(std::string& why) {
    if (!opts_.reopen_camera) return true;
    return opts_.reopen_camera(why);
}

void LinkProbe::release_servos() noexcept {
    try {
        if (opts_.release) {
            opts_.release();
            return;
        }
        if (!client_.connected()) return;
        client_.limp();  // LIMP (two STOPs on a protocol 1.1 board): every pulse off, idle
    } catch (...) {
        // A board that cannot be reached cannot be released; its failsafe holds a pose, limp
        // after a reset.
    }
}

}  // namespace gl::rig
