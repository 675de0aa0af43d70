#include "hil_board.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace gl::hil::test {

using namespace std::chrono;

std::string real_board_port() {
    const char* p = std::getenv("GAITLAB_HIL_PORT");
    return p ? p : "";
}

std::string temp_path(const std::string& stem) {
    static std::atomic<int> n{0};
    return std::string(GAITLAB_BINARY_DIR) + "/hil-" + stem + "-" + std::to_string(getpid()) + "-" +
           std::to_string(n++);
}

SimulatedBoard::SimulatedBoard(const BoardConfig& cfg) {
    edges_path_ = temp_path("edges") + ".txt";
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) throw std::runtime_error("pipe failed");
    std::vector<std::string> args = {
        GAITLAB_HIL_BOARD_EXE, "--edges", edges_path_, "--ina219", cfg.ina219, "--speed", std::to_string(cfg.speed)};
    if (!cfg.elf.empty()) args.insert(args.end(), {"--elf", cfg.elf});
    if (!cfg.bootloader.empty())
        args.insert(args.end(), {"--bootloader", cfg.bootloader, "--high-fuse", cfg.high_fuse});
    if (cfg.auto_reset) args.push_back("--auto-reset");
    if (cfg.uart_stop_after) args.insert(args.end(), {"--uart-stop-after", std::to_string(cfg.uart_stop_after)});
    if (!cfg.eeprom_path.empty()) {
        args.push_back("--eeprom");
        args.push_back(cfg.eeprom_path);
    }
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
        dup2(in[0], STDIN_FILENO);
        dup2(out[1], STDOUT_FILENO);
        close(in[1]);
        close(out[0]);
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    close(in[0]);
    close(out[1]);
    to_board_ = in[1];
    from_board_ = out[0];
    signal(SIGPIPE, SIG_IGN);
    for (;;) {
        std::string l = read_line(10s);
        if (l.empty()) throw std::runtime_error("the simulated board did not start: " + cfg.elf + " " + cfg.bootloader);
        if (l.rfind("PTY ", 0) == 0) pty_ = l.substr(4);
        if (l == "READY") break;
    }
}

SimulatedBoard::~SimulatedBoard() {
    try {
        quit();
    } catch (...) {
    }
    if (!std::getenv("GAITLAB_HIL_KEEP")) std::remove(edges_path_.c_str());  // keep for a post-mortem
}

void SimulatedBoard::quit() {
    if (pid_ <= 0) return;
    if (to_board_ >= 0) close(to_board_);
    to_board_ = -1;
    int status = 0;
    for (int i = 0; i < 500; ++i) {  // up to 5 s, then kill our own child
        if (waitpid(pid_, &status, WNOHANG) == pid_) break;
        if (i == 499) {
            kill(pid_, SIGKILL);
            waitpid(pid_, &status, 0);
        }
        usleep(10000);
    }
    pid_ = -1;
    if (from_board_ >= 0) close(from_board_);
    from_board_ = -1;
}

std::string SimulatedBoard::read_line(milliseconds timeout) {
    auto deadline = steady_clock::now() + timeout;
    for (;;) {
        size_t nl = buf_.find('\n');
        if (nl != std::string::npos) {
            std::string l = buf_.substr(0, nl);
            buf_.erase(0, nl + 1);
            return l;
        }
        auto left = duration_cast<milliseconds>(deadline - steady_clock::now()).count();
        if (left <= 0) return "";
        pollfd p{from_board_, POLLIN, 0};
        if (poll(&p, 1, int(left)) <= 0) continue;
        char b[512];
        ssize_t n = read(from_board_, b, sizeof b);
        if (n <= 0) return "";
        buf_.append(b, size_t(n));
    }
}

void SimulatedBoard::control(const std::string& line) {
    std::string l = line + "\n";
    if (write(to_board_, l.data(), l.size()) != ssize_t(l.size()))
        throw std::runtime_error("board control pipe closed");
    std::string word = line.substr(0, line.find(' '));
    for (;;) {
        std::string r = read_line(5s);
        if (r.empty()) throw std::runtime_error("no DONE from the board for '" + line + "'");
        if (r == "DONE " + word) return;
    }
}

uint64_t SimulatedBoard::stat(const std::string& key) {
    std::string l = "stats\n";
    if (write(to_board_, l.data(), l.size()) != ssize_t(l.size()))
        throw std::runtime_error("board control pipe closed");
    for (;;) {
        std::string r = read_line(5s);
        if (r.empty()) throw std::runtime_error("no STATS from the board");
        if (r.rfind("STATS ", 0) != 0) continue;
        std::istringstream in(r.substr(6));
        std::string kv;
        while (in >> kv) {
            auto eq = kv.find('=');
            if (kv.substr(0, eq) == key) return uint64_t(std::stod(kv.substr(eq + 1)));
        }
        throw std::runtime_error("STATS has no " + key);
    }
}

void SimulatedBoard::wait_sim_ms(double ms, std::chrono::seconds wall_limit) {
    constexpr double kCyclesPerMs = 16000;  // the ATmega328P at 16 MHz
    const uint64_t target = stat("cycle") + static_cast<uint64_t>(ms * kCyclesPerMs);
    const auto give_up = steady_clock::now() + wall_limit;
    while (stat("cycle") < target) {
        if (steady_clock::now() > give_up)
            throw std::runtime_error("the simulated board did not run " + std::to_string(ms) + " ms in " +
                                     std::to_string(wall_limit.count()) + " s of wall time");
        usleep(2000);
    }
}

std::optional<proto::TrialDoneWire> wait_trial_done_board(link::Client& client, SimulatedBoard* sim, double ms) {
    if (!sim) return client.wait_trial_done(std::chrono::milliseconds(static_cast<int64_t>(ms)));
    constexpr double kCyclesPerMs = 16000;  // the ATmega328P at 16 MHz
    const uint64_t target = sim->stat("cycle") + static_cast<uint64_t>(ms * kCyclesPerMs);
    const auto give_up = steady_clock::now() + std::chrono::seconds(120);
    while (true) {
        if (auto done = client.wait_trial_done(std::chrono::milliseconds(20))) return done;
        if (sim->stat("cycle") >= target || steady_clock::now() > give_up)
            return client.wait_trial_done(std::chrono::milliseconds(0));
    }
}

void wait_board_ms(SimulatedBoard* sim, double ms) {
    if (sim) sim->wait_sim_ms(ms);
    else std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms));
}

EdgeLog EdgeLog::load(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read edge log " + path);
    EdgeLog log;
    uint64_t rise[10] = {};
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        if (line[0] == '#') {
            auto p = line.find("f_cpu=");
            if (p != std::string::npos) log.f_cpu = uint32_t(std::stoul(line.substr(p + 6)));
            continue;
        }
        std::istringstream l(line);
        uint64_t cyc;
        int ch, level;
        if (!(l >> cyc >> ch >> level) || ch < 0 || ch > 9)
            throw std::runtime_error("bad edge log line in " + path + ": " + line);
        if (ch == 9) {
            (level ? log.tick_rise : log.tick_fall).push_back(cyc);
            continue;
        }
        if (level) {
            rise[ch] = cyc;
        } else if (rise[ch]) {
            log.pulses[ch].push_back({rise[ch], double(cyc - rise[ch]) * 1e6 / log.f_cpu});
            rise[ch] = 0;
        }
    }
    return log;
}

std::vector<Pulse> EdgeLog::window(int ch, uint64_t from, uint64_t to) const {
    std::vector<Pulse> out;
    for (const Pulse& p : pulses[ch])
        if (p.rise_cycle >= from && p.rise_cycle < to) out.push_back(p);
    return out;
}

SerialLines::SerialLines(const std::string& path) {
    fd_ = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw std::runtime_error("cannot open serial port " + path + ": " + std::strerror(errno));
    termios t{};
    tcgetattr(fd_, &t);
    cfmakeraw(&t);
    cfsetispeed(&t, B115200);
    cfsetospeed(&t, B115200);
    tcsetattr(fd_, TCSANOW, &t);
}

SerialLines::~SerialLines() {
    if (fd_ >= 0) close(fd_);
}

void SerialLines::write_raw(const uint8_t* p, size_t n) {
    while (n) {
        ssize_t w = ::write(fd_, p, n);
        if (w < 0 && errno == EAGAIN) {
            usleep(1000);
            continue;
        }
        if (w <= 0) throw std::runtime_error("serial write failed");
        p += w;
        n -= size_t(w);
    }
}

void SerialLines::write_line(const std::string& s) {
    std::string l = s + "\n";
    write_raw(reinterpret_cast<const uint8_t*>(l.data()), l.size());
}

std::optional<std::string> SerialLines::read_line(milliseconds timeout) {
    auto deadline = steady_clock::now() + timeout;
    for (;;) {
        size_t nl = buf_.find('\n');
        if (nl != std::string::npos) {
            std::string l = buf_.substr(0, nl);
            buf_.erase(0, nl + 1);
            return l;
        }
        auto left = duration_cast<milliseconds>(deadline - steady_clock::now()).count();
        if (left <= 0) return std::nullopt;
        pollfd p{fd_, POLLIN, 0};
        if (poll(&p, 1, int(left)) <= 0) continue;
        char b[256];
        ssize_t n = ::read(fd_, b, sizeof b);
        if (n > 0) buf_.append(b, size_t(n));
    }
}

std::optional<std::string> SerialLines::wait_for(const std::string& prefix, milliseconds timeout) {
    auto deadline = steady_clock::now() + timeout;
    for (;;) {
        auto left = duration_cast<milliseconds>(deadline - steady_clock::now());
        if (left.count() <= 0) return std::nullopt;
        auto l = read_line(left);
        if (!l) return std::nullopt;
        if (l->rfind(prefix, 0) == 0) return l;
    }
}

}  // namespace gl::hil::test
