// gaitlab-emu: the firmware core on an emulated board behind a pseudo-terminal.
//
// The FIRST line on stdout is the pty slave path (open it like the board's serial port).
// Realtime (default): the board runs against the wall clock until SIGINT/SIGTERM.
// --stepped: board time moves only when stdin says `step <us>`; each step is answered with
// `t <now_us>` on stdout (errors with `error <what>`), so a test controls time exactly.
#include <CLI/CLI.hpp>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "emulated_board.h"
#include "pseudo_terminal.h"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

void install_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a blocking poll() returns EINTR at once
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
}

// Handles one stdin line in stepped mode; returns false on `quit`.
bool handle_line(const std::string& line, gl::emu::EmulatedBoard& board) {
    if (line.empty()) return true;
    if (line == "quit") return false;
    unsigned long long us = 0;
    char extra = 0;
    if (std::sscanf(line.c_str(), "step %llu %c", &us, &extra) == 1) {
        board.advance_us(us);
        std::printf("t %llu\n", static_cast<unsigned long long>(board.now_us()));
    } else if (line == "now") {
        std::printf("t %llu\n", static_cast<unsigned long long>(board.now_us()));
    } else {
        std::printf("error stdin line '%s': expected 'step <us>', 'now' or 'quit'\n", line.c_str());
    }
    std::fflush(stdout);
    return true;
}

void run_stepped(gl::emu::EmulatedBoard& board) {
    board.boot();
    std::string pending;
    char buf[4096];
    while (!g_stop.load()) {
        pollfd pfd{STDIN_FILENO, POLLIN, 0};
        const int r = ::poll(&pfd, 1, 200);
        if (r <= 0) continue;  // timeout or EINTR: check the stop flag
        const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
        if (n <= 0) return;  // stdin closed: the controlling test is gone
        pending.append(buf, static_cast<size_t>(n));
        size_t nl;
        while ((nl = pending.find('\n')) != std::string::npos) {
            std::string line = pending.substr(0, nl);
            pending.erase(0, nl + 1);
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (!handle_line(line, board)) return;
        }
    }
}

}  // namespace

// NOLINTNEXTLINE(bugprone-exception-escape): only the option set-up before the try throws, and its options are fixed
int main(int argc, char** argv) {
    CLI::App app{"gaitlab-emu: the gaitlab firmware on an emulated board behind a pseudo-terminal"};
    std::string eeprom, reset_cause = "power_on", symlink_path;
    bool no_ina = false, ina_nack = false, stepped = false, watchdog = false;
    double supply_v = 5.0, line_drop = 0.0, line_corrupt = 0.0, tx_drop = 0.0, tx_corrupt = 0.0;
    uint64_t seed = 1;
    uint32_t baud = 115200;
    app.add_option("--eeprom", eeprom, "EEPROM image file (created blank on first use); default: in memory");
    app.add_option("--reset-cause", reset_cause, "reset cause the firmware sees at boot")
        ->check(CLI::IsMember({"power_on", "external", "brown_out", "watchdog"}));
    app.add_flag("--no-ina219", no_ina, "no INA219 on the bus (its address NACKs)");
    app.add_flag("--ina219-nack", ina_nack, "INA219 present but NACKing every data byte");
    app.add_flag("--stepped", stepped, "board time advanced by stdin lines 'step <us>', answered 't <now_us>'");
    app.add_option("--symlink", symlink_path, "also create this symlink to the pty slave (removed at exit)");
    app.add_option("--supply-v", supply_v, "servo supply voltage (V) before internal-resistance sag")
        ->check(CLI::Range(0.0, 26.0));
    app.add_option("--seed", seed, "seed of the sensor noise and line faults");
    app.add_option("--baud", baud, "emulated line rate in bytes*10/s (8N1); 0 = ideal wire");
    app.add_option("--line-drop", line_drop, "probability that a host->board byte is lost")
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--line-corrupt", line_corrupt, "probability that a host->board byte is corrupted")
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--tx-drop", tx_drop, "probability that a board->host byte is lost")->check(CLI::Range(0.0, 1.0));
    app.add_option("--tx-corrupt", tx_corrupt, "probability that a board->host byte is corrupted")
        ->check(CLI::Range(0.0, 1.0));
    app.add_flag("--watchdog", watchdog, "arm the 250 ms watchdog: the board resets when the firmware stops kicking");
    CLI11_PARSE(app, argc, argv);

    try {
        gl::emu::EmulatorOptions opt;
        opt.eeprom_path = eeprom;
        opt.reset_cause = gl::emu::parse_reset_cause(reset_cause);
        opt.clock = stepped ? gl::emu::ClockMode::stepped : gl::emu::ClockMode::realtime;
        opt.ina219_present = !no_ina;
        opt.ina219_nack = ina_nack;
        opt.power.supply_v = static_cast<float>(supply_v);
        opt.power.seed = seed;
        opt.uart.baud = baud;
        opt.uart.rx_faults = {line_drop, line_corrupt, seed ^ 0x9E3779B97F4A7C15ull};
        opt.uart.tx_faults = {tx_drop, tx_corrupt, seed ^ 0xC2B2AE3D27D4EB4Full};
        opt.watchdog_timeout_us = watchdog ? 250000u : 0u;

        install_signals();
        auto pty = std::make_shared<gl::emu::PseudoTerminal>(symlink_path);
        gl::emu::EmulatedBoard board(opt, pty);
        std::printf("%s\n", pty->slave_path().c_str());
        std::fflush(stdout);
        std::fprintf(stderr, "gaitlab-emu: %s clock, reset cause %s, eeprom %s, INA219 %s\n",
                     stepped ? "stepped" : "realtime", reset_cause.c_str(),
                     eeprom.empty() ? "in memory" : eeprom.c_str(),
                     no_ina ? "absent" : (ina_nack ? "nacking" : "at 0x40"));
        if (stepped) run_stepped(board);
        else board.run_realtime(g_stop);
        std::fprintf(stderr, "gaitlab-emu: stopped at t = %llu us after %llu ticks, %llu resets\n",
                     static_cast<unsigned long long>(board.now_us()), static_cast<unsigned long long>(board.ticks()),
                     static_cast<unsigned long long>(board.resets()));
        return 0;  // the pty (and its symlink) go away with their owner
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gaitlab-emu: %s\n", e.what());
        return 1;
    }
}
