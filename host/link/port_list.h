// Serial ports on this machine (libserialport), and which of them look like a robot board.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace gl::link {

struct PortInfo {
    std::string path;
    std::string description;
    std::string transport;  // usb, bluetooth, native
    int usb_vid = -1;
    int usb_pid = -1;
    std::string manufacturer, product, serial;
    std::string board;  // e.g. "Arduino Uno", "CH340 (Nano clone)"; empty if not a known board
};

std::vector<PortInfo> list_ports();
// The single port whose USB VID/PID is a known ATmega328P board; nullopt if none.
// Throws std::runtime_error listing them when several match.
std::optional<std::string> find_board_port();
// Where a board that was on another port is now (it was reset, unplugged, or the OS renamed
// it): the port with its USB serial number; without a serial (or none matching), the single
// port with its USB VID/PID. nullopt when none or several match.
std::optional<std::string> refind_board_port(const std::vector<PortInfo>& ports, const std::string& usb_serial,
                                             int usb_vid, int usb_pid);
// Board name for a USB VID/PID, empty if unknown.
std::string known_board(int vid, int pid);

}  // namespace gl::link
