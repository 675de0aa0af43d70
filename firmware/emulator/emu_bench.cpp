// gaitlab-emu-bench: figures for the emulator (it asserts nothing).
//  1. stepped speed: board seconds per wall second running trials of the paper's gait on the
//     real firmware in-process (what the trainer and the twin get);
//  2. realtime tick timing: interval between tick() calls against the wall clock (jitter);
//  3. pty round trip: HELLO_REQUEST -> ACK latency through the pseudo-terminal in realtime.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "protocol/paper_gaits.h"
#include "core/firmware.h"
#include "emulated_board.h"
#include "protocol/frame.h"
#include "protocol/messages.h"
#include "pseudo_terminal.h"

using namespace gl;
using Clock = std::chrono::steady_clock;

namespace {

std::vector<uint8_t> framed(const proto::Frame& f) {
    uint8_t buf[proto::kMaxEncodedFrame];
    const size_t n = proto::encode_frame(f, buf, sizeof buf);
    return std::vector<uint8_t>(buf, buf + n);
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

void bench_stepped() {
    emu::EmulatorOptions opt;
    emu::EmulatedBoard board(opt);
    auto* link = board.host_link();
    board.advance_us(50000);
    const proto::GaitWire g = proto::paper_active_gait_wire();
    proto::Frame f;
    uint8_t seq = 1;
    proto::encode(g, f, seq++);
    link->host_write(framed(f));
    board.advance_us(20000);

    const int trials = 5;
    const uint64_t board_start = board.now_us();
    const auto wall_start = Clock::now();
    proto::FrameDecoder dec;
    int done = 0;
    for (int t = 0; t < trials; ++t) {
        proto::encode(proto::StartTrialWire{7, 1}, f, seq++);  // 7 cycles = 5.53 s, as spec §6
        link->host_write(framed(f));
        bool finished = false;
        for (int k = 0; k < 40 && !finished; ++k) {
            proto::encode_empty(proto::kGetStatus, f, seq++);  // keeps the failsafe quiet
            link->host_write(framed(f));
            board.advance_us(200000);
            for (uint8_t b : link->host_read()) {
                proto::Frame r;
                proto::TrialDoneWire td{};
                if (dec.push(b, r) == proto::FrameDecoder::Result::frame && proto::decode(r, td)) {
                    finished = true;
                    if (t == 0)
                        std::printf(
                            "stepped: trial 1 ended %s after %u ms, %u samples, charge %.1f mA*s, energy %.1f mJ\n",
                            proto::end_reason_name(td.end_reason), td.duration_ms, td.samples, td.charge_uas / 1000.0,
                            td.energy_uj / 1000.0);
                }
            }
        }
        done += finished;
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    const double board_s = (board.now_us() - board_start) * 1e-6;
    std::printf(
        "stepped: %d/%d trials of 7 x 790 ms, %.2f board s in %.3f wall s = %.0fx real time, "
        "%.1f us wall per 10 ms tick (incl. 10 polls)\n",
        done, trials, board_s, wall_s, board_s / wall_s, wall_s * 1e6 / (board_s * 100.0));
}

// Wraps the real firmware to timestamp its tick() calls.
class TimedFirmware final : public emu::FirmwareInstance {
public:
    TimedFirmware(const hal::Board& b, std::vector<double>& intervals)
        : inner_(emu::make_real_firmware(b)), intervals_(intervals) {}
    void begin() override { inner_->begin(); }
    void poll() override { inner_->poll(); }
    void tick(bool frame_start) override {
        const auto now = Clock::now();
        if (have_last_) intervals_.push_back(std::chrono::duration<double, std::micro>(now - last_).count());
        last_ = now;
        have_last_ = true;
        inner_->tick(frame_start);
    }
private:
    std::unique_ptr<emu::FirmwareInstance> inner_;
    std::vector<double>& intervals_;
    Clock::time_point last_;
    bool have_last_ = false;
};

int open_serial(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    termios tio{};
    tcgetattr(fd, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd, TCSANOW, &tio);
    return fd;
}

void bench_realtime() {
    std::vector<double> intervals;
    intervals.reserve(1000);
    emu::EmulatorOptions opt;
    opt.clock = emu::ClockMode::realtime;
    auto pty = std::make_shared<emu::PseudoTerminal>();
    emu::EmulatedBoard board(opt, pty,
                             [&](const hal::Board& b) { return std::make_unique<TimedFirmware>(b, intervals); });
    const int fd = open_serial(pty->slave_path());
    std::atomic<bool> stop{false};
    std::thread runner([&] { board.run_realtime(stop); });

    // Round trips while the board runs (telemetry streams meanwhile at 20 Hz).
    std::vector<double> rtt;
    proto::FrameDecoder dec;
    for (int i = 0; i < 100; ++i) {
        proto::Frame f;
        const uint8_t seq = static_cast<uint8_t>(i + 1);
        proto::encode_empty(proto::kHelloRequest, f, seq);
        const auto bytes = framed(f);
        const auto t0 = Clock::now();
        (void)!::write(fd, bytes.data(), bytes.size());
        bool got = false;
        while (!got && Clock::now() - t0 < std::chrono::seconds(1)) {
            pollfd p{fd, POLLIN, 0};
            ::poll(&p, 1, 50);
            uint8_t buf[512];
            const ssize_t n = ::read(fd, buf, sizeof buf);
            for (ssize_t k = 0; k < n; ++k) {
                proto::Frame r;
                if (dec.push(buf[k], r) == proto::FrameDecoder::Result::frame && r.type == proto::kAck && r.seq == seq)
                    got = true;
            }
        }
        if (got) rtt.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        std::this_thread::sleep_for(std::chrono::milliseconds(15));
    }
    stop = true;
    runner.join();
    ::close(fd);
    std::printf(
        "realtime: %zu tick intervals, median %.0f us, p99 %.0f us, max %.0f us (target %u us), "
        "%llu ticks skipped to catch up\n",
        intervals.size(), percentile(intervals, 0.5), percentile(intervals, 0.99),
        intervals.empty() ? 0.0 : *std::max_element(intervals.begin(), intervals.end()), kTickPeriodUs,
        static_cast<unsigned long long>(board.late_ticks()));
    std::printf(
        "pty round trip (HELLO_REQUEST -> ACK, 115200 baud emulated): %zu/100 answered, median %.2f ms, "
        "p99 %.2f ms\n",
        rtt.size(), percentile(rtt, 0.5), percentile(rtt, 0.99));
}

}  // namespace

int main() {
    bench_stepped();
    bench_realtime();
    return 0;
}
