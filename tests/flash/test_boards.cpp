#include <doctest/doctest.h>

#include "flash/boards.h"

using namespace gl::flash;

TEST_CASE("each board maps to its bootloader's baud rate and the flash it leaves (the Arduino IDE's figures)") {
    const Board* uno = find_board("uno");
    const Board* nano = find_board("nano");
    const Board* old = find_board("nano-old");
    REQUIRE(uno);
    REQUIRE(nano);
    REQUIRE(old);
    CHECK(&default_board() == uno);
    CHECK(uno->baud == 115200);
    CHECK(uno->app_bytes == 32256);
    CHECK(nano->baud == 115200);
    CHECK(nano->app_bytes == 30720);
    CHECK(old->baud == 57600);
    CHECK(old->app_bytes == 30720);  // a 31,000 B image does not fit the old Nano
    CHECK(find_board("mega") == nullptr);
    CHECK(board_names() == "uno, nano, nano-old");
    // The flash each leaves is what its fuses' boot section leaves.
    for (const Board* b : {uno, nano, old}) {
        CHECK(boot_reset(b->high_fuse));
        CHECK(32768 - boot_section_bytes(b->high_fuse) == b->app_bytes);
    }
}

TEST_CASE("the high fuse's BOOTSZ bits give the ATmega328P's boot section sizes") {
    CHECK(boot_section_bytes(0xDE) == 512);
    CHECK(boot_section_bytes(0xDC) == 1024);
    CHECK(boot_section_bytes(0xDA) == 2048);
    CHECK(boot_section_bytes(0xD8) == 4096);
    CHECK_FALSE(boot_reset(0xDF));
}
