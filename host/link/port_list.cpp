#include "link/port_list.h"

#include <libserialport.h>

#include <stdexcept>

namespace gl::link {

std::string known_board(int vid, int pid) {
    struct Known {
        int vid, pid;
        const char* name;
    };
    static const Known kKnown[] = {
        {0x2341, 0x0043, "Arduino Uno R3"},      {0x2341, 0x0001, "Arduino Uno"},
        {0x2341, 0x0243, "Arduino Uno (16U2)"},  {0x2A03, 0x0043, "Arduino Uno (arduino.org)"},
        {0x1A86, 0x7523, "CH340 (Nano clone)"},  {0x0403, 0x6001, "FTDI FT232R (Nano v3)"},
        {0x10C4, 0xEA60, "CP210x (Nano clone)"},
    };
    for (const auto& k : kKnown)
        if (k.vid == vid && k.pid == pid) return k.name;
    return "";
}

namespace {
std::string str(const char* s) { return s ? s : ""; }
}  // namespace

std::vector<PortInfo> list_ports() {
    sp_port** ports = nullptr;
    std::vector<PortInfo> out;
    if (sp_list_ports(&ports) != SP_OK) {
        char* msg = sp_last_error_message();
        std::string m = str(msg);
        sp_free_error_message(msg);
        throw std::runtime_error("cannot list serial ports: " + m);
    }
    for (int i = 0; ports[i]; ++i) {
        PortInfo p;
        p.path = str(sp_get_port_name(ports[i]));
        p.description = str(sp_get_port_description(ports[i]));
        switch (sp_get_port_transport(ports[i])) {
        case SP_TRANSPORT_USB: {
            p.transport = "usb";
            int vid = -1, pid = -1;
            if (sp_get_port_usb_vid_pid(ports[i], &vid, &pid) == SP_OK) {
                p.usb_vid = vid;
                p.usb_pid = pid;
            }
            p.manufacturer = str(sp_get_port_usb_manufacturer(ports[i]));
            p.product = str(sp_get_port_usb_product(ports[i]));
            p.serial = str(sp_get_port_usb_serial(ports[i]));
            p.board = known_board(p.usb_vid, p.usb_pid);
            break;
        }
        case SP_TRANSPORT_BLUETOOTH: p.transport = "bluetooth"; break;
        default: p.transport = "native"; break;
        }
        out.push_back(std::move(p));
    }
    sp_free_port_list(ports);
    return out;
}

std::optional<std::string> find_board_port() {
    std::vector<std::string> hits;
    for (const auto& p : list_ports())
        if (!p.board.empty()) hits.push_back(p.path);
    if (hits.empty()) return std::nullopt;
    if (hits.size() > 1) {
        std::string all;
        for (auto& h : hits) all += " " + h;
        throw std::runtime_error("several boards found (" + all.substr(1) + "): name one with --port");
    }
    return hits.front();
}

std::optional<std::string> refind_board_port(const std::vector<PortInfo>& ports, const std::string& usb_serial,
                                             int usb_vid, int usb_pid) {
    if (!usb_serial.empty())
        for (const auto& p : ports)
            if (p.serial == usb_serial) return p.path;
    if (usb_vid < 0 || usb_pid < 0) return std::nullopt;
    std::optional<std::string> hit;
    for (const auto& p : ports)
        if (p.usb_vid == usb_vid && p.usb_pid == usb_pid && (usb_serial.empty() || p.serial.empty())) {
            if (hit) return std::nullopt;  // several: do not guess
            hit = p.path;
        }
    return hit;
}

}  // namespace gl::link
