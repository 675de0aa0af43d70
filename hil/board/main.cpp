// gaitlab-hil-board: runs the real firmware ELF on a simulated ATmega328P board (see sim_board.h).
//
//   gaitlab-hil-board --elf build/host/avr-firmware/firmware/gaitlab_fw.elf [--pty-link PATH]
//                     [--edges FILE] [--eeprom FILE] [--ina219 present|absent|nack]
//                     [--speed 1.0] [--seconds N]
//                     [--bootloader HEX [--high-fuse 0xDE] [--auto-reset] [--uart-stop-after N]]
// With --bootloader the board starts in that bootloader (the application flash blank, or holding
// --elf), fused as --high-fuse says, and can be flashed with avrdude -c arduino over the pty.
//
// Prints "PTY <slave path>" then "READY" on stdout. Control lines on stdin (one per line):
//   reset | power | ina219 <present|absent|nack> | timer1-stop | stats | save-eeprom | quit
// ("timer1-stop" masks the Timer1 compare interrupt: the firmware's tick stops, see sim_board.h)
// "stats" answers "STATS cycle=<n> ticks=<n> tick_max=<cycles> tick_mean=<cycles> edges=<n>
// ina219_transactions=<n> uart_out=<n> uart_in=<n> stack_free=<bytes> stack_used=<bytes>
// resets=<n> port_opens=<n> uart_stopped=<0|1> spm_writes=<pages> spm_refused=<n> app_crc=<crc32>
// pc=<byte address>".
// End of stdin also quits, so the board never
// outlives the test that started it.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "sim_board.h"

namespace {

void print_stats(const gl::hil::SimBoard& b) {
    const auto& t = b.pins().tick_stats();
    std::printf(
        "STATS cycle=%llu ticks=%llu tick_max=%llu tick_mean=%.1f edges=%llu "
        "ina219_transactions=%u uart_out=%llu uart_in=%llu stack_free=%d stack_used=%d "
        "resets=%llu port_opens=%llu uart_stopped=%d spm_writes=%llu spm_refused=%llu app_crc=%lu pc=%lu\n",
        (unsigned long long)b.cycle(), (unsigned long long)t.count, (unsigned long long)t.max_cycles, t.mean_cycles(),
        (unsigned long long)b.pins().edges(), b.twi().transactions(), (unsigned long long)b.uart().bytes_to_host(),
        (unsigned long long)b.uart().bytes_from_host(), b.stack_use().free_bytes, b.stack_use().used_bytes,
        (unsigned long long)b.resets(), (unsigned long long)b.uart().opens(), b.uart().stopped() ? 1 : 0,
        (unsigned long long)b.spm_pages_written(), (unsigned long long)b.spm_refused(),
        (unsigned long)b.app_flash_crc(), (unsigned long)b.pc());
    std::fflush(stdout);
}

}  // namespace

// NOLINTNEXTLINE(bugprone-exception-escape): only the option set-up before the try throws, and its options are fixed
int main(int argc, char** argv) {
    CLI::App app{"simulated gaitlab robot board (simavr ATmega328P) running the firmware ELF"};
    gl::hil::SimBoardOptions opt;
    std::string sensor = "present";
    double seconds = 0;
    std::string high_fuse = "0xDE";
    app.add_option("--elf", opt.elf, "firmware ELF to run (with --bootloader: the application already in flash)")
        ->check(CLI::ExistingFile);
    app.add_option("--bootloader", opt.bootloader_hex,
                   "start in this bootloader (Intel HEX), e.g. optiboot_atmega328.hex")
        ->check(CLI::ExistingFile);
    app.add_option("--high-fuse", high_fuse, "with --bootloader: high fuse (BOOTRST, BOOTSZ): 0xDE Uno, 0xDA Nano");
    app.add_flag("--auto-reset", opt.auto_reset, "reset the board each time a program opens the pty (the Uno's DTR)");
    app.add_option("--uart-stop-after", opt.uart_stop_after, "stop answering after this many bytes from the host");
    app.add_option("--pty-link", opt.pty_link, "make this symlink to the board's serial pty");
    app.add_option("--edges", opt.edges_path, "record servo and tick pin edges to this file");
    app.add_option("--eeprom", opt.eeprom_path, "EEPROM image file, loaded at start and saved at exit");
    app.add_option("--ina219", sensor, "INA219 on the bus: present, absent or nack");
    app.add_option("--speed", opt.speed, "simulated seconds per wall second (0 = as fast as possible)");
    app.add_option("--seconds", seconds, "stop after this many simulated seconds (0 = run until quit)");
    CLI11_PARSE(app, argc, argv);

    try {
        opt.sensor = gl::hil::parse_sensor_mode(sensor);
        if (opt.elf.empty() && opt.bootloader_hex.empty())
            throw std::invalid_argument("give --elf, --bootloader or both");
        size_t used = 0;
        const unsigned long fuse = std::stoul(high_fuse, &used, 0);
        if (used != high_fuse.size() || fuse > 0xFF)
            throw std::invalid_argument("--high-fuse " + high_fuse + " is not a byte");
        opt.high_fuse = uint8_t(fuse);
        gl::hil::SimBoard board(opt);
        std::printf("PTY %s\nREADY\n", board.pty_path().c_str());
        std::fflush(stdout);

        fcntl(STDIN_FILENO, F_SETFL, fcntl(STDIN_FILENO, F_GETFL) | O_NONBLOCK);
        std::string line_buf;
        bool stdin_open = true;
        int div = 0;
        auto control = [&] {
            if (!stdin_open || ++div < 10) return;  // every 10 ms of simulated time
            div = 0;
            char buf[256];
            ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
            if (n == 0) {
                stdin_open = false;
                board.stop();
                return;
            }
            if (n < 0) return;
            line_buf.append(buf, size_t(n));
            size_t nl;
            while ((nl = line_buf.find('\n')) != std::string::npos) {
                std::istringstream cmd(line_buf.substr(0, nl));
                line_buf.erase(0, nl + 1);
                std::string word, arg;
                cmd >> word >> arg;
                if (word == "quit") board.stop();
                else if (word == "reset") board.reset_external();
                else if (word == "power") board.reset_power_on();
                else if (word == "ina219") board.set_sensor(gl::hil::parse_sensor_mode(arg));
                else if (word == "stats") print_stats(board);
                else if (word == "save-eeprom") board.save_eeprom();
                else if (word == "timer1-stop") board.stop_timer1_tick();
                else if (!word.empty()) std::fprintf(stderr, "gaitlab-hil-board: unknown control '%s'\n", word.c_str());
                if (word == "reset" || word == "power" || word == "ina219" || word == "save-eeprom" ||
                    word == "timer1-stop") {
                    std::printf("DONE %s\n", word.c_str());
                    std::fflush(stdout);
                }
            }
        };
        bool ok = board.run(seconds, control);
        board.pins().flush();
        print_stats(board);
        if (!ok) {
            std::fprintf(stderr, "gaitlab-hil-board: the simulated core crashed at cycle %llu\n",
                         (unsigned long long)board.cycle());
            return 3;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gaitlab-hil-board: %s\n", e.what());
        return 2;
    }
    return 0;
}
