// Test-side handle on the board under test: the simulated board (a gaitlab-hil-board child
// process driven over its stdin/stdout) or, when GAITLAB_HIL_PORT names a serial port, a real
// board on that port (then only the serial port is available: no pin edges, no reset knobs).
#pragma once
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "link/client.h"

namespace gl::hil::test {

// GAITLAB_HIL_PORT, or empty for the simulated board.
std::string real_board_port();

struct BoardConfig {
    std::string elf;                 // firmware image (simulated board only)
    std::string ina219 = "present";  // present | absent | nack
    std::string eeprom_path;         // optional EEPROM image kept across restarts
    double speed = 1.0;              // simulated seconds per wall second
    std::string bootloader;          // start in this bootloader (Intel HEX); elf may then be empty
    std::string high_fuse = "0xDE";  // with a bootloader: BOOTRST + boot section size
    bool auto_reset = false;         // reset whenever a program opens the pty (the Uno's DTR)
    uint64_t uart_stop_after = 0;    // the board stops answering after this many bytes from the host
};

class SimulatedBoard {
public:
    explicit SimulatedBoard(const BoardConfig& cfg);  // starts the board; throws on failure
    ~SimulatedBoard();                                // quits it (closing stdin) and reaps it
    SimulatedBoard(const SimulatedBoard&) = delete;
    SimulatedBoard& operator=(const SimulatedBoard&) = delete;

    const std::string& pty() const { return pty_; }
    const std::string& edges_path() const { return edges_path_; }
    // Sends a control line ("reset", "ina219 absent", ...) and waits for its DONE line.
    void control(const std::string& line);
    // "stats" line as key=value pairs, e.g. stat("ticks").
    uint64_t stat(const std::string& key);
    // Blocks until ms of simulated time have passed on the board (its cycle counter), however
    // slowly the simulation runs on a loaded machine; throws after wall_limit of wall time (a
    // board that stopped running).
    void wait_sim_ms(double ms, std::chrono::seconds wall_limit = std::chrono::seconds(120));
    void quit();  // stop and wait (flushes the edge log)

private:
    std::string read_line(std::chrono::milliseconds timeout);
    pid_t pid_ = -1;
    int to_board_ = -1, from_board_ = -1;
    std::string pty_, edges_path_, buf_;
};

// Lets ms of board time pass: simulated time on the simulated board (sim), the wall clock on a
// real one (sim == nullptr).
void wait_board_ms(SimulatedBoard* sim, double ms);

// Waits for TRIAL_DONE for up to ms of board time (as wait_board_ms), however slowly the
// simulated board runs on a loaded machine.
std::optional<proto::TrialDoneWire> wait_trial_done_board(link::Client& client, SimulatedBoard* sim, double ms);

// One pulse on one channel, from the edge log.
struct Pulse {
    uint64_t rise_cycle;
    double width_us;
};

struct EdgeLog {
    uint32_t f_cpu = 16000000;
    std::vector<Pulse> pulses[9];
    std::vector<uint64_t> tick_rise;  // tick-busy pin rises (the firmware's tick() starts)
    std::vector<uint64_t> tick_fall;
    static EdgeLog load(const std::string& path);
    // Pulses of channel ch rising in [from, to) cycles.
    std::vector<Pulse> window(int ch, uint64_t from, uint64_t to) const;
};

// Raw line-oriented serial port (termios, 115200 8N1, raw) for the bring-up image's monitor.
class SerialLines {
public:
    explicit SerialLines(const std::string& path);
    ~SerialLines();
    void write_line(const std::string& s);
    void write_raw(const uint8_t* p, size_t n);
    // Next complete line (without '\n'), or nullopt after timeout.
    std::optional<std::string> read_line(std::chrono::milliseconds timeout);
    // Reads lines until one starts with prefix; nullopt on timeout.
    std::optional<std::string> wait_for(const std::string& prefix, std::chrono::milliseconds timeout);

private:
    int fd_ = -1;
    std::string buf_;
};

std::string temp_path(const std::string& stem);

}  // namespace gl::hil::test
