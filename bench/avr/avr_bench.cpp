// avr_bench: figures of the ATmega328P firmware, measured on the simulated board (simavr counts
// every cycle). Prints:
//  - control tick cost (cycles, worst and mean, and % of the 10 ms tick) of the real firmware,
//    idle and while running a trial of the paper's active-back gait with telemetry every 50 ms
//    (the trainer's) and every 10 ms (every tick);
//  - servo edge jitter under UART + I2C load (bring-up image: fixed widths, the UART answering a
//    line every ~2 ms, the INA219 read every tick), and the frame period spread of the real
//    firmware during the trial;
//  - flash and static RAM of both images against their budget (budget.cmake), and the stack
//    high-water mark of the firmware run (from the RAM it paints at boot).
// The IK figures (cycles per leg, error vs double) come from bench/avr_ik/run.sh.
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "link/client.h"
#include "sim_board.h"

using namespace gl;
using namespace std::chrono_literals;

namespace {

struct Edge {
    uint64_t cycle;
    int ch;
    int level;
};

std::vector<Edge> load_edges(const std::string& path) {
    std::vector<Edge> e;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream l(line);
        Edge x{};
        l >> x.cycle >> x.ch >> x.level;
        e.push_back(x);
    }
    return e;
}

struct Stats {
    double min = 1e18, max = -1e18, sum = 0;
    size_t n = 0;
    void add(double v) {
        min = std::min(min, v);
        max = std::max(max, v);
        sum += v;
        ++n;
    }
    double mean() const { return n ? sum / double(n) : 0; }
};

// Tick cost (tick pin high time) of ticks starting in [from, to).
Stats tick_cost(const std::vector<Edge>& e, uint64_t from, uint64_t to) {
    Stats s;
    uint64_t rise = 0;
    for (const Edge& x : e) {
        if (x.ch != 9) continue;
        if (x.level) rise = x.cycle;
        else if (rise >= from && rise < to) s.add(double(x.cycle - rise));
    }
    return s;
}

// The same split into the ticks that start a servo frame (the motion ticks: a servo pulse rises
// within 5 ms after them, 3 ms after the frame start) and the half-frame ones (the next rise is
// ~13 ms away). Only meaningful while the servos are on.
void tick_cost_by_kind(const std::vector<Edge>& e, uint64_t from, uint64_t to, Stats& frame, Stats& mid) {
    std::vector<uint64_t> rises;
    for (const Edge& x : e)
        if (x.ch <= 8 && x.level) rises.push_back(x.cycle);
    uint64_t rise = 0;
    for (const Edge& x : e) {
        if (x.ch != 9) continue;
        if (x.level) {
            rise = x.cycle;
        } else if (rise >= from && rise < to) {
            auto next = std::lower_bound(rises.begin(), rises.end(), rise);
            const bool starts_frame = next != rises.end() && *next - rise < 16 * 5000;
            (starts_frame ? frame : mid).add(double(x.cycle - rise));
        }
    }
}

void size_report(const char* name, const std::string& elf) {
    std::string cmd = std::string(GAITLAB_AVR_SIZE) + " -A " + elf;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return;
    std::map<std::string, long> sec;
    char buf[256];
    while (fgets(buf, sizeof buf, p)) {
        char n[64];
        long sz, addr;
        if (std::sscanf(buf, "%63s %ld %ld", n, &sz, &addr) == 3) sec[n] = sz;
    }
    pclose(p);
    long flash = sec[".text"] + sec[".data"], ram = sec[".data"] + sec[".bss"] + sec[".noinit"];
    std::printf("  %-10s flash %6ld B (%5.1f %% of the %d B budget)   static RAM %5ld B (%5.1f %% of %d B)\n", name,
                flash, 100.0 * flash / GAITLAB_FLASH_BUDGET, GAITLAB_FLASH_BUDGET, ram,
                100.0 * ram / GAITLAB_RAM_BUDGET, GAITLAB_RAM_BUDGET);
}

int open_raw(const std::string& path) {
    int fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    termios t{};
    tcgetattr(fd, &t);
    cfmakeraw(&t);
    tcsetattr(fd, TCSANOW, &t);
    return fd;
}

void bringup_jitter() {
    hil::SimBoardOptions o;
    o.elf = GAITLAB_AVR_BRINGUP_ELF;
    o.edges_path = "/tmp/gaitlab-avr-bench-bringup-" + std::to_string(getpid()) + ".txt";
    hil::SimBoard board(o);
    std::atomic<bool> done{false};
    std::atomic<uint64_t> load_from{0}, load_to{0};
    std::atomic<int> phase{0};
    std::thread host([&] {
        int fd = open_raw(board.pty_path());
        std::this_thread::sleep_for(300ms);
        // One command at a time, each answered before the next: a burst would overrun the
        // monitor's 64-byte receive ring while it waits to send its answers.
        std::vector<std::string> cmds;
        cmds.reserve(10);
        for (int ch = 0; ch < 9; ++ch)
            cmds.push_back("P " + std::to_string(ch) + " " + std::to_string(1000 + 111 * ch) + "\n");
        cmds.push_back("L 1\n");
        for (const std::string& c : cmds) {
            (void)!write(fd, c.data(), c.size());
            std::string got;
            char b[64];
            const auto give_up = std::chrono::steady_clock::now() + 2s;
            while (got.find("OK\n") == std::string::npos && std::chrono::steady_clock::now() < give_up) {
                const ssize_t n = read(fd, b, sizeof b);
                if (n > 0) got.append(b, size_t(n));
                else std::this_thread::sleep_for(1ms);
            }
            if (got.find("OK\n") == std::string::npos) std::fprintf(stderr, "avr_bench: no OK for %s", c.c_str());
        }
        std::this_thread::sleep_for(300ms);
        phase = 1;
        // UART load: T after T, each sent once the previous answer (~19 bytes, 1.65 ms at
        // 115200 baud) is complete. On a wall-clock timer, a simulation running below ~0.83 x
        // real time would get commands faster than it can answer them: the monitor's poll would
        // never return, the tick would stop and the watchdog would reset the board mid-bench.
        auto end = std::chrono::steady_clock::now() + 3s;
        char buf[512];
        while (std::chrono::steady_clock::now() < end) {
            (void)!write(fd, "T\n", 2);
            std::string got;
            const auto give_up = std::chrono::steady_clock::now() + 1s;
            while (got.find('\n') == std::string::npos && std::chrono::steady_clock::now() < give_up) {
                const ssize_t n = read(fd, buf, sizeof buf);
                if (n > 0) got.append(buf, size_t(n));
                else std::this_thread::sleep_for(200us);
            }
        }
        phase = 2;
        close(fd);
        done = true;
    });
    board.run(0, [&] {
        if (phase == 1 && !load_from) load_from = board.cycle();
        if (phase == 2 && !load_to) load_to = board.cycle();
        if (done) board.stop();
    });
    host.join();
    board.pins().flush();
    const uint64_t i2c = board.twi().transactions();
    const uint64_t uart = board.uart().bytes_to_host() + board.uart().bytes_from_host();
    auto e = load_edges(o.edges_path);
    std::remove(o.edges_path.c_str());
    double worst_w = 0, worst_p = 0, worst_err = 0;
    uint64_t rise[9] = {}, prev_rise[9] = {};
    Stats w[9], per[9];
    for (const Edge& x : e) {
        if (x.ch > 8 || x.cycle < load_from || x.cycle >= load_to) continue;
        if (x.level) {
            if (rise[x.ch]) prev_rise[x.ch] = rise[x.ch];
            rise[x.ch] = x.cycle;
            if (prev_rise[x.ch]) per[x.ch].add(double(rise[x.ch] - prev_rise[x.ch]) / 16.0);
        } else if (rise[x.ch]) {
            double us = double(x.cycle - rise[x.ch]) / 16.0;
            w[x.ch].add(us);
            worst_err = std::max(worst_err, std::fabs(us - (1000 + 111 * x.ch)));
        }
    }
    for (int ch = 0; ch < 9; ++ch) {
        worst_w = std::max(worst_w, w[ch].max - w[ch].min);
        worst_p = std::max(worst_p, per[ch].max - per[ch].min);
    }
    std::printf("servo edges under load (bring-up image, %.1f s: %llu UART bytes, %llu INA219 transactions):\n",
                double(load_to - load_from) / 16e6, (unsigned long long)uart, (unsigned long long)i2c);
    std::printf("  pulse width spread (max over 9 channels)   %.3f us   (target <= 1 us)\n", worst_w);
    std::printf("  worst width error vs the command           %.3f us\n", worst_err);
    std::printf("  frame period spread (max over 9 channels)  %.3f us\n", worst_p);
    Stats t = tick_cost(e, load_from, load_to);
    std::printf("  bring-up tick (3 INA219 register reads)    mean %.0f max %.0f cycles\n", t.mean(), t.max);
}

// AVR_BENCH_PROFILE=1: where the trial's tick cycles go, per function (self time, from
// `avr-nm -n` of the firmware ELF), per tick of the trial window.
// With `handlers_only`, only the interrupt handlers (__vector_*) and what they call are listed: the
// outside-the-tick profile, whose rest is the main loop polling. With `dump`, the per-address
// cycles go to AVR_BENCH_PROFILE_DUMP as well (the tick's profile only: the others would
// overwrite it).
void tick_profile_report(const std::vector<uint64_t>& from, const std::vector<uint64_t>& to, size_t ticks,
                         const char* title, bool handlers_only, bool write_dump) {
    std::string nm = GAITLAB_AVR_SIZE;
    const size_t k = nm.rfind("size");
    if (k == std::string::npos) return;
    nm.replace(k, 4, "nm");
    FILE* p = popen((nm + " -n -C " + GAITLAB_AVR_FW_ELF).c_str(), "r");
    if (!p) return;
    std::vector<std::pair<unsigned long, std::string>> syms;
    char line[512];
    while (fgets(line, sizeof line, p)) {
        unsigned long a;
        char type;
        int off = 0;
        if (std::sscanf(line, "%lx %c %n", &a, &type, &off) >= 2 &&
            (type == 'T' || type == 't' || type == 'W' || type == 'w') && a < 0x8000) {
            std::string name(line + off);
            while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
            // The linker's RAM constants (__stack = 0x8ff, __heap_end) look like weak code
            // symbols: taken as such, they would take over the self time of the code after 0x8ff.
            if (name == "__stack" || name == "__heap_end") continue;
            syms.emplace_back(a, name);
        }
    }
    pclose(p);
    std::map<std::string, uint64_t> per;
    uint64_t total = 0;
    // AVR_BENCH_PROFILE_DUMP=file: the tick's cycles per program address too ("0x<addr> <cycles>"),
    // for `avr-addr2line` when a function's self time needs its source lines.
    const char* dump_path = write_dump ? getenv("AVR_BENCH_PROFILE_DUMP") : nullptr;
    FILE* dump = dump_path ? std::fopen(dump_path, "w") : nullptr;
    for (size_t w = 0; w < to.size(); ++w) {
        const uint64_t c = to[w] - (w < from.size() ? from[w] : 0);
        if (!c) continue;
        total += c;
        if (dump) std::fprintf(dump, "0x%lx %llu\n", (unsigned long)(w * 2), (unsigned long long)c);
        const unsigned long a = w * 2;
        auto it = std::upper_bound(syms.begin(), syms.end(), std::make_pair(a, std::string("\xff")));
        per[it == syms.begin() ? std::string("?") : std::prev(it)->second] += c;
    }
    if (dump) std::fclose(dump);
    std::vector<std::pair<uint64_t, std::string>> v;
    for (auto& x : per)
        if (!handlers_only || x.first.rfind("__vector_", 0) == 0) v.emplace_back(x.second, x.first);
    std::sort(v.rbegin(), v.rend());
    std::printf("  %s (self cycles per trial tick, %zu ticks):\n", title, ticks);
    for (size_t i = 0; i < v.size() && i < 40; ++i)
        std::printf("    %8.0f %5.1f %%  %s\n", double(v[i].first) / double(ticks ? ticks : 1),
                    100.0 * v[i].first / total, v[i].second.c_str());
}

// One trial of the paper's active gait with telemetry every telemetry_ms (the trainer's default is
// 50 ms; 10 ms, every tick, is the link's heaviest load); the stack and the profile are printed
// by the run with `full`.
void firmware_trial(uint16_t telemetry_ms, bool full) {
    hil::SimBoardOptions o;
    o.elf = GAITLAB_AVR_FW_ELF;
    o.edges_path = "/tmp/gaitlab-avr-bench-fw-" + std::to_string(getpid()) + ".txt";
    o.profile_tick = full && getenv("AVR_BENCH_PROFILE") != nullptr;
    hil::SimBoard board(o);
    std::vector<uint64_t> prof_from, prof_to, out_from, out_to;
    std::atomic<int> phase{0};
    std::atomic<uint64_t> marks[4] = {};
    std::string failure;
    std::thread host([&] {
        try {
            link::ClientOptions co;
            co.port = board.pty_path();
            co.reply_timeout = 1500ms;
            link::Client c(co);
            c.connect();
            std::this_thread::sleep_for(500ms);
            phase = 1;  // idle window
            std::this_thread::sleep_for(1000ms);
            phase = 2;
            // A profiled simulation runs slower than the wall clock the keep-alive follows, so the
            // failsafe is long there.
            c.set_link_config(o.profile_tick ? 10000 : 500, telemetry_ms);
            proto::GaitWire g{};
            g.period_ms = 790;
            const uint16_t ph[5] = {5800, 1300, 1300, 2000, 800}, du[5] = {5600, 3000, 4300, 5200, 5000};
            for (int i = 0; i < 5; ++i) {
                g.phase[i] = ph[i];
                g.duty[i] = du[i];
            }
            g.stride_cmm = 3500;
            c.set_gait(g);
            c.set_keepalive(true);
            c.start_trial(3, 1);
            phase = 3;  // trial window
            auto done = c.wait_trial_done(5s);
            phase = 4;
            if (!done) failure = "no TRIAL_DONE within 5 s";
            else if (done->end_reason != uint8_t(proto::EndReason::completed))
                failure = "trial ended with reason " + std::to_string(done->end_reason);
            c.set_keepalive(false);
        } catch (const std::exception& e) {
            failure = e.what();
        }
        phase = 5;
    });
    board.run(0, [&] {
        int p = phase;
        if (p == 5 && !marks[3]) p = 4;  // the host went 4 -> 5 between two callbacks
        if (p >= 1 && p <= 4 && !marks[p - 1]) {
            marks[p - 1] = board.cycle();
            if (p == 3) prof_from = board.tick_profile(), out_from = board.outside_tick_profile();
            if (p == 4) prof_to = board.tick_profile(), out_to = board.outside_tick_profile();
        }
        if (phase == 5) board.stop();
    });
    host.join();
    board.pins().flush();
    auto e = load_edges(o.edges_path);
    std::remove(o.edges_path.c_str());
    if (!failure.empty()) {
        std::printf("firmware trial failed: %s\n", failure.c_str());
        return;
    }
    Stats idle = tick_cost(e, marks[0], marks[1]);
    Stats trial = tick_cost(e, marks[2] + 16 * 20000, marks[3]);  // skip the first 20 ms
    const double tick_cycles = 160000.0;
    if (full) {
        std::printf("control tick of the real firmware (cycles at 16 MHz, tick = 160000 cycles):\n");
        std::printf(
            "  idle (INA219 sampling, telemetry 50 ms)             mean %6.0f (%4.1f %%)  worst %6.0f (%4.1f %%)  n=%zu\n",
            idle.mean(), 100 * idle.mean() / tick_cycles, idle.max, 100 * idle.max / tick_cycles, idle.n);
    }
    std::printf(
        "  trial, telemetry every %2u ms (gait, IK x4, energy) mean %6.0f (%4.1f %%)  worst %6.0f (%4.1f %%)  n=%zu   (target <= 10 %%)\n",
        unsigned(telemetry_ms), trial.mean(), 100 * trial.mean() / tick_cycles, trial.max,
        100 * trial.max / tick_cycles, trial.n);
    Stats frame, mid;
    tick_cost_by_kind(e, marks[2] + 16 * 20000, marks[3], frame, mid);
    std::printf(
        "      frame-start ticks (the motion)                 mean %6.0f (%4.1f %%)  worst %6.0f (%4.1f %%)  n=%zu\n",
        frame.mean(), 100 * frame.mean() / tick_cycles, frame.max, 100 * frame.max / tick_cycles, frame.n);
    std::printf(
        "      half-frame ticks                               mean %6.0f (%4.1f %%)  worst %6.0f (%4.1f %%)  n=%zu\n",
        mid.mean(), 100 * mid.mean() / tick_cycles, mid.max, 100 * mid.max / tick_cycles, mid.n);
    if (!full) return;
    // Frame period spread during the trial: the first rise of each frame (its offset is 0).
    Stats per;
    uint64_t last_first = 0, last_any = 0;
    for (const Edge& x : e) {
        if (x.ch > 8 || !x.level || x.cycle < marks[2] || x.cycle >= marks[3]) continue;
        if (last_any && x.cycle - last_any < 16 * 5000) {
            last_any = x.cycle;
            continue;  // a later rise of the same frame
        }
        if (last_first) per.add(double(x.cycle - last_first) / 16.0);
        last_first = last_any = x.cycle;
    }
    std::printf("  frame period during the trial              %.3f .. %.3f us (spread %.3f us, n=%zu)\n", per.min,
                per.max, per.max - per.min, per.n);
    const hil::SimBoard::StackUse st = board.stack_use();
    std::printf("stack high-water mark (boot, SET_GAIT validation, trial): %d B used, %d B never touched\n",
                st.used_bytes, st.free_bytes);
    if (!prof_to.empty()) {
        tick_profile_report(prof_from, prof_to, trial.n, "tick profile", false, true);
        tick_profile_report(out_from, out_to, trial.n, "interrupt handlers between the ticks", true, false);
        // The main loop's work between the ticks (the telemetry frames the tick found due, replies)
        // next to its idle polling: what the CPU does outside the control tick.
        tick_profile_report(out_from, out_to, trial.n,
                            "everything between the ticks (main loop: telemetry, polling; handlers)", false, false);
    }
}

}  // namespace

int main() {
    std::printf("gaitlab avr_bench (simavr ATmega328P @ 16 MHz)\n\n");
    std::printf("images:\n");
    size_report("gaitlab_fw", GAITLAB_AVR_FW_ELF);
    size_report("bringup", GAITLAB_AVR_BRINGUP_ELF);
    std::printf("\n");
    bringup_jitter();
    std::printf("\n");
    firmware_trial(50, true);
    firmware_trial(10, false);
    std::printf("\nIK cycles per leg and angle error vs double: bench/avr_ik/run.sh\n");
    return 0;
}
