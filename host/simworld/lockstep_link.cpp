#include "simworld/lockstep_link.h"

#include <chrono>
#include <stdexcept>

#include "memory_transport.h"

namespace gl::simworld {

LockstepLink::LockstepLink(const VirtualClock& clock, CountingTransport& transport, std::function<bool()> step)
    : clock_(clock), transport_(transport), step_(std::move(step)) {}

bool LockstepLink::run_until(double deadline_s, const std::function<bool()>& done) {
    if (running_) throw std::logic_error("LockstepLink::run_until: called from a callback of a step");
    running_ = true;
    struct Reset {
        bool& b;
        ~Reset() { b = false; }
    } reset{running_};
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    const auto spent = [&](Clock::time_point t1) { link_s_ += std::chrono::duration<double>(t1 - t0).count(); };
    for (;;) {
        if (done && done()) break;
        if (clock_.now_s() >= deadline_s) {
            spent(Clock::now());
            return false;
        }
        if (tick_) tick_(clock_.now_s());
        const auto t1 = Clock::now();
        spent(t1);
        const bool stepped = step_();
        t0 = Clock::now();
        if (!stepped) {
            const bool ok = done && done();
            spent(Clock::now());
            return ok;
        }
        deliver();
    }
    spent(Clock::now());
    return true;
}

void LockstepLink::deliver() {
    const WirePort& port = transport_.port();
    if (!opened_) {
        if (port.wire) port.wire->host_read();  // nobody has the port open: the bytes are lost
        return;
    }
    if (port.transport != opened_) {
        LostFn lost = std::move(lost_);
        const std::string name = name_;
        close();
        if (lost) lost("the sim board's port " + name + " went away (unplugged)");
        return;
    }
    const std::vector<uint8_t> bytes = wire_->host_read();
    if (!bytes.empty() && bytes_) bytes_(bytes.data(), bytes.size());
}

void LockstepLink::open(const std::string& port, BytesFn bytes, LostFn lost) {
    const WirePort& p = transport_.port();
    if (!p.wire || p.path != port)
        throw std::runtime_error(
            "cannot open " + port + ": " +
            (p.path.empty() ? std::string("the sim board is unplugged") : "the sim board's port is " + p.path));
    opened_ = p.transport;
    wire_ = p.wire;
    name_ = port;
    bytes_ = std::move(bytes);
    lost_ = std::move(lost);
    wire_->host_read();  // what the board sent before the open is not seen
}

void LockstepLink::close() {
    opened_.reset();
    wire_ = nullptr;
    bytes_ = nullptr;
    lost_ = nullptr;
}

bool LockstepLink::write(const uint8_t* p, size_t n) {
    if (!opened_ || transport_.port().transport != opened_) return false;
    wire_->host_write(p, n);
    return true;
}

}  // namespace gl::simworld
