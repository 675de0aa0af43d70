// `gaitlab flash` with the real avrdude (-c arduino) against the simulated board started in a real
// Arduino bootloader: the fuses' boot reset vector, SPM into the application flash only (the
// lock bits), and a reset each time the port is opened (the Uno's DTR). The bootloaders come
// from Debian's arduino-core-avr. avrdude's waits are real time, so the limits here are
// generous; the board runs in simulated time, throttled to real time.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <boost/crc.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "flash/boards.h"
#include "flash/intel_hex.h"
#include "hil_board.h"
#include "shell_run.h"

using namespace gl::hil::test;

#ifdef GAITLAB_CLI_EXE
namespace {

bool have_avrdude() { return std::system("command -v avrdude > /dev/null 2>&1") == 0; }

const std::string kHex = std::string(GAITLAB_AVR_FW_ELF).substr(0, std::string(GAITLAB_AVR_FW_ELF).size() - 4) + ".hex";

// The bootloader image of this board, or why it cannot be used (then the test skips).
std::string bootloader_for(const gl::flash::Board& b, std::string& why) {
    std::string path = std::string(GAITLAB_ARDUINO_BOOTLOADERS) + "/" + std::string(b.bootloader_file);
    if (!std::ifstream(path)) {
        why = path + " is not installed (apt-get install arduino-core-avr)";
        return "";
    }
    try {
        const auto img = gl::flash::read_intel_hex(path);
        const uint32_t start = 32768 - gl::flash::boot_section_bytes(b.high_fuse);
        if (img.chunks.empty() || img.chunks.front().address < start || img.end() > 32768) {
            char w[160];
            std::snprintf(w, sizeof w, " holds 0x%04X-0x%04X, outside the boot section 0x%04X-0x7FFF",
                          img.chunks.empty() ? 0u : img.chunks.front().address, img.end() - 1, start);
            why = path + w;
            return "";
        }
    } catch (const std::exception& e) {
        why = std::string("the installed image does not fit a real chip: ") + e.what();
        return "";
    }
    return path;
}

uint32_t crc_of_app(const std::string& hex, uint32_t app_bytes) {
    const auto flat = gl::flash::read_intel_hex(hex).flat(app_bytes);
    boost::crc_32_type crc;
    crc.process_bytes(flat.data(), flat.size());
    return crc.checksum();
}

void flash_and_hello(const gl::flash::Board& b) {
    if (!real_board_port().empty()) {
        MESSAGE("skipped on the real board: this test flashes the simulated one");
        return;
    }
    std::string why;
    const std::string boot = bootloader_for(b, why);
    if (boot.empty()) {
        MESSAGE("skipped: no usable bootloader for --board " << std::string(b.name) << ": " << why);
        return;
    }
    if (!have_avrdude()) {
        MESSAGE("skipped: avrdude is not installed");
        return;
    }
    BoardConfig c;
    c.bootloader = boot;  // the application flash starts blank
    char fuse[8];
    std::snprintf(fuse, sizeof fuse, "0x%02X", b.high_fuse);
    c.high_fuse = fuse;
    c.auto_reset = true;
    SimulatedBoard board(c);
    CHECK(board.stat("app_crc") != crc_of_app(kHex, b.app_bytes));
    const ShellRun r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --port " + board.pty() + " --board " +
                                 std::string(b.name) + " --hex " + kHex + " --hello-timeout-ms 10000");
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("written and verified") != std::string::npos);
    CHECK(r.out.find("firmware running: protocol") != std::string::npos);
    MESSAGE("--board " << std::string(b.name) << ": flash, verify and HELLO took " << r.seconds << " s");
    // What the bootloader wrote is the image, page by page.
    const auto img = gl::flash::read_intel_hex(kHex);
    CHECK(board.stat("app_crc") == crc_of_app(kHex, b.app_bytes));
    CHECK(board.stat("spm_writes") == (img.end() + 127) / 128);
    CHECK(board.stat("spm_refused") == 0);
    CHECK(board.stat("port_opens") >= 1);  // avrdude (the HELLO's open may come within one poll of its close)
}

}  // namespace

TEST_CASE(
    "gaitlab flash writes the firmware through the old Nano's real bootloader, verifies it, and the board answers HELLO") {
    flash_and_hello(*gl::flash::find_board("nano-old"));
}

TEST_CASE(
    "gaitlab flash writes the firmware through the Uno's real optiboot, verifies it, and the board answers HELLO") {
    flash_and_hello(*gl::flash::find_board("uno"));
}

TEST_CASE("a board that stops answering mid-write ends within the stall limit with the stopped-at diagnosis") {
    if (!real_board_port().empty()) {
        MESSAGE("skipped on the real board");
        return;
    }
    const gl::flash::Board& b = *gl::flash::find_board("nano-old");
    std::string why;
    const std::string boot = bootloader_for(b, why);
    if (boot.empty() || !have_avrdude()) {
        MESSAGE("skipped: " << (boot.empty() ? why : "avrdude is not installed"));
        return;
    }
    BoardConfig c;
    c.bootloader = boot;
    c.high_fuse = "0xDA";
    c.auto_reset = true;
    // Each 128-byte page costs avrdude 136 bytes to send: stop the UART around 40 % of the pages.
    const auto img = gl::flash::read_intel_hex(kHex);
    const uint64_t pages = (img.end() + 127) / 128;
    c.uart_stop_after = pages * 136 * 4 / 10;
    SimulatedBoard board(c);
    const ShellRun r = shell_run(std::string(GAITLAB_CLI_EXE) + " flash --port " + board.pty() +
                                 " --board nano-old --hex " + kHex + " --stall-timeout 10 --timeout 120");
    INFO(r.out);
    CHECK(r.status == 1);
    const size_t at = r.out.find("the write stopped at ");
    REQUIRE(at != std::string::npos);
    const int pct = std::stoi(r.out.substr(at + 21));
    CHECK(pct >= 20);
    CHECK(pct <= 60);
    CHECK(r.out.find("no progress for 10 s") != std::string::npos);
    CHECK(r.out.find("check its power and USB cable") != std::string::npos);
    CHECK(r.out.find("wrong port") == std::string::npos);
    CHECK(r.seconds < 90);
    CHECK(board.stat("uart_stopped") == 1);
    MESSAGE("stopped at " << pct << " %, diagnosed after " << r.seconds << " s");
}
#endif
