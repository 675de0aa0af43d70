#include "simworld/host_guard.h"

#include <poll.h>

#include <algorithm>
#include <chrono>

#include "memory_transport.h"
#include "pseudo_terminal.h"

namespace gl::simworld {

WirePort WirePort::make_pty(const std::string& symlink) {
    auto pty = std::make_shared<emu::PseudoTerminal>(symlink);
    WirePort p;
    p.pty = pty.get();
    p.path = pty->slave_path();
    p.transport = std::move(pty);
    return p;
}

WirePort WirePort::make_wire(unsigned n) {
    auto wire = std::make_shared<emu::MemoryTransport>();
    WirePort p;
    p.wire = wire.get();
    p.path = "sim-wire:" + std::to_string(n);
    p.transport = std::move(wire);
    return p;
}

size_t CountingTransport::read_some(uint8_t* buf, size_t max) {
    if (!port_.transport) return 0;
    const size_t n = port_.transport->read_some(buf, max);
    rx_ += n;
    return n;
}

size_t CountingTransport::write_some(const uint8_t* buf, size_t n) {
    return port_.transport ? port_.transport->write_some(buf, n) : 0;
}

void CountingTransport::service() {
    if (port_.transport) port_.transport->service();
}

int CountingTransport::master_fd() const { return port_.pty ? port_.pty->master_fd() : -1; }

HostSilenceGuard::HostSilenceGuard(double guard_ms, double guard_wait_s, CountingTransport& transport,
                                   const std::atomic<bool>& stop)
    : guard_us_(static_cast<uint64_t>(guard_ms * 1000)),
      guard_wait_s_(guard_wait_s),
      transport_(transport),
      stop_(stop) {}

void HostSilenceGuard::begin(uint64_t now_us) {
    last_rx_ = transport_.rx_bytes();
    guard_point_ = now_us + guard_us_;
}

void HostSilenceGuard::before_step(uint64_t now_us, LoopStats& stats) {
    if (!guard_us_ || now_us < guard_point_) return;
    if (!wait_for_host(stats)) guard_point_ = now_us + guard_us_;  // dead host: crawl on
    else guard_point_ = now_us + 1000;                             // bytes are waiting: read them in this step
}

void HostSilenceGuard::after_step(uint64_t now_us, LoopStats& stats) {
    const uint64_t rx = transport_.rx_bytes();
    if (rx == last_rx_) return;
    stats.host_bytes += rx - last_rx_;
    last_rx_ = rx;
    guard_point_ = now_us + guard_us_;
}

bool HostSilenceGuard::wait_for_host(LoopStats& stats) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto waited_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    ++stats.guard_waits;
    bool got = false;
    while (!stop_.load()) {
        const double left = guard_wait_s_ - waited_s();
        if (left <= 0) break;
        pollfd p{transport_.master_fd(), POLLIN, 0};  // -1 (unplugged): poll only waits
        const int r = ::poll(&p, 1, std::max(1, std::min(50, static_cast<int>(left * 1000))));
        if (r > 0 && (p.revents & POLLIN)) {
            got = true;
            break;
        }
    }
    if (!got) ++stats.guard_timeouts;
    stats.guard_wait_s += waited_s();
    return got;
}

}  // namespace gl::simworld
