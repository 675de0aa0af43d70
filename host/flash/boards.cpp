#include "flash/boards.h"

namespace gl::flash {

namespace {

constexpr Board kBoards[] = {
    {"uno", "Arduino Uno", "optiboot, 512 B boot section", 115200, 32768 - 512, 0xDE,
     "optiboot/optiboot_atmega328.hex"},
    {"nano", "Arduino Nano (bootloader since 2018)", "optiboot, fused for a 2 KB boot section", 115200, 32768 - 2048,
     0xDA, "optiboot/optiboot_atmega328.hex"},
    {"nano-old", "Arduino Nano (old bootloader)", "ATmegaBOOT_168_atmega328, 2 KB boot section", 57600, 32768 - 2048,
     0xDA, "atmega/ATmegaBOOT_168_atmega328.hex"},
};

}  // namespace

const Board& default_board() { return kBoards[0]; }

const Board* find_board(std::string_view name) {
    for (const Board& b : kBoards)
        if (b.name == name) return &b;
    return nullptr;
}

std::string board_names() {
    std::string s;
    for (const Board& b : kBoards) s += (s.empty() ? "" : ", ") + std::string(b.name);
    return s;
}

std::string boards_help() {
    std::string s;
    for (const Board& b : kBoards)
        s += std::string(b.name) + ": " + std::string(b.description) + ", " + std::string(b.bootloader) + ", " +
             std::to_string(b.baud) + " baud, " + std::to_string(b.app_bytes) + " B for the firmware\n";
    if (!s.empty()) s.pop_back();
    return s;
}

uint32_t boot_section_bytes(uint8_t high_fuse) { return 512u << (3 - ((high_fuse >> 1) & 3)); }

bool boot_reset(uint8_t high_fuse) { return (high_fuse & 1) == 0; }

}  // namespace gl::flash
