// The sim world's side of a lock-step link (link::LinkDriver): the host's client opens the
// board's in-process wire by name ("sim-wire:N", SimWorld::port_path()), and every wait of the
// host runs the world's steps on the host's thread until what it waits for has happened or its
// virtual deadline has come. After each step the bytes the board sent go to the client; a wire
// unplugged by a replug fault is reported lost once. Before each step the client's tick runs
// (its keepalive). The emulated UART gives both directions the line rate (SimWorldOptions::baud).
//
// Threads: one, the host thread that waits (SimWorld in lock-step mode has no loop thread).
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "link/link_driver.h"
#include "simworld/host_guard.h"
#include "simworld/virtual_clock.h"

namespace gl::simworld {

class LockstepLink final : public link::LinkDriver {
public:
    // step: one step of the world; false once the world has stopped.
    LockstepLink(const VirtualClock& clock, CountingTransport& transport, std::function<bool()> step);

    double now_s() override { return clock_.now_s(); }
    bool run_until(double deadline_s, const std::function<bool()>& done) override;
    void open(const std::string& port, BytesFn bytes, LostFn lost) override;
    void close() override;
    bool write(const uint8_t* p, size_t n) override;
    void on_tick(std::function<void(double now_s)> tick) override { tick_ = std::move(tick); }
    // Wall seconds spent in run_until outside the world's steps (SimStats::link_s).
    double link_s() const { return link_s_; }

private:
    void deliver();  // after a step: the board's bytes to the host, or the loss of its port

    const VirtualClock& clock_;
    CountingTransport& transport_;
    std::function<bool()> step_;
    std::shared_ptr<emu::ByteTransport> opened_;  // the wire the host has open (kept alive by it)
    emu::MemoryTransport* wire_ = nullptr;
    std::string name_;
    BytesFn bytes_;
    LostFn lost_;
    std::function<void(double)> tick_;
    bool running_ = false;  // inside run_until (a callback must not run the world again)
    double link_s_ = 0;
};

}  // namespace gl::simworld
