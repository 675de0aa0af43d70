// The host-silence guard of the sim world's clock, and the board's port that counts the host's
// bytes for it. The firmware stops a trial after 500 ms of board time without a valid frame from
// the host; a sim running many times faster than the wall clock would get there while the host
// is merely descheduled. So board time runs at most guard_ms ahead of the last host byte: there
// the loop waits (wall clock, polling the pty master) up to guard_wait_s for host traffic, and
// if none comes it moves on by another guard_ms and waits again, so a dead host still gets the
// failsafe. guard_ms = 0 turns the guard off.
//
// Threads: the loop thread only (CountingTransport is read inside board.advance_us on that
// thread, and plugged and unplugged by the fault injector there), so there is no lock.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "byte_transport.h"
#include "simworld/sim_stats.h"

namespace gl::emu {
class MemoryTransport;
class PseudoTerminal;
}  // namespace gl::emu

namespace gl::simworld {

// One plug of the board's USB cable: a pty (a device path for any serial client), or in lock-step
// mode an in-process wire (emu::MemoryTransport) named "sim-wire:N" that the world's LinkDriver
// opens.
struct WirePort {
    std::shared_ptr<emu::ByteTransport> transport;
    emu::PseudoTerminal* pty = nullptr;    // the pty, when it is one
    emu::MemoryTransport* wire = nullptr;  // the in-process wire, when it is one
    std::string path;                      // the pty's slave path or the wire's name

    static WirePort make_pty(const std::string& symlink);
    static WirePort make_wire(unsigned n);
};

// The board's port, counting the bytes the host sent. Unplugged (a replug fault), nothing comes
// in and what the board sends is lost.
class CountingTransport final : public emu::ByteTransport {
public:
    explicit CountingTransport(WirePort port) : port_(std::move(port)) {}
    size_t read_some(uint8_t* buf, size_t max) override;
    size_t write_some(const uint8_t* buf, size_t n) override;
    void service() override;
    uint64_t rx_bytes() const { return rx_; }
    void plug(WirePort port) { port_ = std::move(port); }
    void unplug() { port_ = WirePort{}; }           // the port is closed (the host's end hangs up)
    const WirePort& port() const { return port_; }  // transport null while unplugged
    int master_fd() const;                          // the pty's master; -1 while unplugged or a wire

private:
    WirePort port_;
    uint64_t rx_ = 0;
};

class HostSilenceGuard {
public:
    // stop: the world's stop request (ends a wait early).
    HostSilenceGuard(double guard_ms, double guard_wait_s, CountingTransport& transport, const std::atomic<bool>& stop);

    void begin(uint64_t now_us);  // the loop starts at board time now_us
    // Before a step at board time now_us: waits for the host if board time reached the guard point.
    void before_step(uint64_t now_us, LoopStats& stats);
    // After a step that ended at now_us: host bytes read in it (stats.host_bytes) move the guard point.
    void after_step(uint64_t now_us, LoopStats& stats);

private:
    bool wait_for_host(LoopStats& stats);  // true: the host's bytes are waiting; false: timed out

    const uint64_t guard_us_;
    const double guard_wait_s_;
    CountingTransport& transport_;
    const std::atomic<bool>& stop_;
    uint64_t guard_point_ = 0;
    uint64_t last_rx_ = 0;
};

}  // namespace gl::simworld
