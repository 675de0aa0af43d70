// The boards `gaitlab flash` knows: which bootloader each ships with, the baud rate it talks at
// and how much flash it leaves for the application (the Arduino IDE's upload.maximum_size for
// that board). The fuses are those the Arduino IDE burns with the bootloader: the high fuse
// sets BOOTRST (reset into the bootloader) and the boot section size.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace gl::flash {

struct Board {
    std::string_view name;             // --board value
    std::string_view description;      // for --help and messages
    std::string_view bootloader;       // what runs in the boot section
    unsigned baud;                     // the bootloader's rate
    uint32_t app_bytes;                // application flash the bootloader leaves
    uint8_t high_fuse;                 // BOOTSZ1:0 and BOOTRST as the Arduino IDE burns them
    std::string_view bootloader_file;  // the bootloader's image, under the Arduino core's bootloaders/
};

const Board& default_board();  // the Uno
const Board* find_board(std::string_view name);
std::string board_names();  // "uno, nano, nano-old"
std::string boards_help();  // one line per board for --help

// The boot section a high fuse selects on the ATmega328P (BOOTSZ1:0: 11 = 512 B ... 00 = 4 KB)
// and whether BOOTRST sends the reset there.
uint32_t boot_section_bytes(uint8_t high_fuse);
bool boot_reset(uint8_t high_fuse);

}  // namespace gl::flash
