// gaitlab flash --port PORT [--board uno|nano|nano-old] [--hex FILE] [--baud 115200|57600]
//               [--avrdude PATH] [--stall-timeout S] [--timeout S] [--no-wait]
//
// Flashes the robot firmware through the board's Arduino bootloader with avrdude (-c arduino),
// then waits for the new firmware's HELLO. The HEX file is read and checked first (every record,
// and the size against what the board's bootloader leaves), so a bad file fails here with its
// line, not halfway through a flash. avrdude checks the signature (no -F) and verifies after
// writing (no -V); it runs without a shell under a stall and an overall time limit, and its
// output is read as it comes (host/flash/avrdude_log.h) to say how far it got when it fails.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.h"
#include "flash/avrdude_log.h"
#include "flash/avrdude_run.h"
#include "flash/boards.h"
#include "flash/intel_hex.h"
#include "link/client.h"

namespace {

namespace fs = std::filesystem;
namespace fl = gl::flash;

constexpr const char* kImage = "gaitlab_fw.hex";

// Where the firmware image is found without --hex: first the host build's own nested AVR build,
// next to this program (build/host/bin/gaitlab -> build/host/avr-firmware/firmware/), then the
// avr preset's build seen from the current directory (build/avr/firmware/).
std::vector<fs::path> default_hex_candidates() {
    std::vector<fs::path> c;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) c.push_back(exe.parent_path().parent_path() / "avr-firmware" / "firmware" / kImage);
    c.push_back(fs::path("build") / "avr" / "firmware" / kImage);
    return c;
}

std::string default_hex() {
    const auto c = default_hex_candidates();
    for (const auto& p : c)
        if (fs::exists(p)) return p.lexically_normal().string();
    std::string looked;
    for (const auto& p : c) looked += (looked.empty() ? "" : ", ") + p.lexically_normal().string();
    throw std::runtime_error("no firmware image (looked for " + looked +
                             "): build it with `cmake --preset avr && cmake --build build/avr` (gives "
                             "build/avr/firmware/gaitlab_fw.hex), or `cmake --build build/host --target "
                             "gaitlab_avr_firmware` (gives build/host/avr-firmware/firmware/gaitlab_fw.hex), or "
                             "pass --hex FILE");
}

struct FlashOptions {
    std::string port;
    std::string hex;
    std::string board = std::string(fl::default_board().name);
    unsigned baud = 0;  // 0: the board's
    std::string avrdude = "avrdude";
    bool no_wait = false;
    int hello_timeout_ms = 5000;
    double stall_s = 30;
    double total_s = 180;
};

void flash(const FlashOptions& o) {
    const fl::Board* board = fl::find_board(o.board);
    if (!board) throw std::invalid_argument("--board " + o.board + ": not one of " + fl::board_names());
    if (o.baud != 0 && o.baud != 115200 && o.baud != 57600)
        throw std::invalid_argument("--baud " + std::to_string(o.baud) +
                                    ": the Arduino bootloaders talk at 115200 (optiboot: Uno, new Nano) or "
                                    "57600 (old Nano bootloader)");
    if (o.stall_s <= 0 || o.total_s <= 0) throw std::invalid_argument("--stall-timeout and --timeout must be positive");
    const unsigned baud = o.baud ? o.baud : board->baud;
    const std::string hex = o.hex.empty() ? default_hex() : o.hex;

    const fl::HexImage img = fl::read_intel_hex(hex);
    if (img.data_bytes() == 0) throw std::runtime_error(hex + ": no data records");
    if (img.end() > board->app_bytes)
        throw std::runtime_error(hex + ": the image reaches byte " + std::to_string(img.end()) + ", beyond the " +
                                 std::to_string(board->app_bytes) + " B that the " + std::string(board->description) +
                                 "'s bootloader leaves (" + std::string(board->bootloader) + "); is --board " +
                                 std::string(board->name) + " right?");
    std::fprintf(stderr, "gaitlab flash: %s (%zu bytes) -> %s, %s, %u baud\n", hex.c_str(), img.data_bytes(),
                 o.port.c_str(), std::string(board->description).c_str(), baud);

    // -D: the bootloader erases page by page itself (a chip erase is not available through it).
    const std::vector<std::string> args = {
        o.avrdude, "-p", "atmega328p",         "-c", "arduino", "-P",
        o.port,    "-b", std::to_string(baud), "-D", "-U",      "flash:w:" + hex + ":i"};
    fl::AvrdudeLog log;
    const fl::RunEnd end = fl::run_avrdude(args, {o.stall_s, o.total_s}, log, [](std::string_view s) {
        std::fwrite(s.data(), 1, s.size(), stderr);  // avrdude's progress, as the user expects it
    });
    const fl::Verdict v = fl::judge(log, end, fl::FlashTarget{o.port, board, baud, o.avrdude});
    if (!v.ok) throw std::runtime_error(v.message());
    std::fprintf(stderr, "gaitlab flash: written and verified in %.1f s%s\n", end.seconds,
                 o.no_wait ? "" : "; waiting for HELLO");
    if (o.no_wait) return;
    gl::link::ClientOptions co;
    co.port = o.port;
    co.hello_timeout = std::chrono::milliseconds(o.hello_timeout_ms);
    gl::link::Client client(co);
    gl::proto::HelloBody h = client.connect();
    std::printf("firmware running: protocol %u.%u, firmware %u.%u, robot %u, reset cause %s, boot %u%s\n",
                h.proto_major, h.proto_minor, h.fw_version >> 8, h.fw_version & 0xFF, h.robot_id,
                gl::proto::reset_cause_name(h.reset_cause), h.boot_counter,
                (h.flags & gl::proto::kHelloFlagCalibrationDefaults) ? " (calibration: defaults)" : "");
}

gl::cli::CommandRegistrar reg("flash", [](CLI::App& app) {
    auto o = std::make_shared<FlashOptions>();
    auto* sub = app.add_subcommand(
        "flash", "flash the robot firmware through the Arduino bootloader (avrdude), then wait for HELLO");
    sub->add_option("--port", o->port, "serial port of the board (e.g. /dev/ttyACM0)")->required();
    sub->add_option(
           "--board", o->board,
           "the board and its bootloader, which set the baud rate and the largest image:\n" + fl::boards_help())
        ->capture_default_str();
    sub->add_option("--hex", o->hex,
                    "Intel HEX image (default: the host build's copy, avr-firmware/firmware/gaitlab_fw.hex next to "
                    "this program's bin/, else build/avr/firmware/gaitlab_fw.hex under the current directory)");
    sub->add_option("--baud", o->baud,
                    "override the board's bootloader baud rate: 115200 (optiboot) or 57600 (old Nano)");
    sub->add_option("--avrdude", o->avrdude, "avrdude program to run")->capture_default_str();
    sub->add_option("--stall-timeout", o->stall_s, "stop avrdude after this many seconds without progress")
        ->capture_default_str();
    sub->add_option("--timeout", o->total_s, "stop avrdude after this many seconds in all")->capture_default_str();
    sub->add_option("--hello-timeout-ms", o->hello_timeout_ms, "how long to wait for the new firmware's HELLO")
        ->capture_default_str();
    sub->add_flag("--no-wait", o->no_wait, "do not wait for HELLO after flashing");
    sub->callback([o] { flash(*o); });
});

}  // namespace
