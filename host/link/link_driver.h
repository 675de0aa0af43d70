// A link whose far end and whose time are driven by the host's own waits: the sim world in
// lock-step (ArduPilot SITL's lock-step, Gazebo's paused stepping). The world advances only
// inside run_until(), on the calling thread, so the host's timeouts, retransmissions and
// keepalives fall on the same virtual instants however loaded the machine is.
//
// Threads: one. Every call, and every callback (the bytes, the loss, the tick), happens on the
// thread that calls run_until(); a callback must not call run_until() itself.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace gl::link {

class LinkDriver {
public:
    using BytesFn = std::function<void(const uint8_t* p, size_t n)>;
    using LostFn = std::function<void(const std::string& why)>;

    virtual ~LinkDriver() = default;
    virtual double now_s() = 0;  // virtual seconds
    // Advances the far end (whole steps) until done() holds (true) or now_s() >= deadline_s or
    // the far end stopped (false). done may be empty: advance to the deadline.
    virtual bool run_until(double deadline_s, const std::function<bool()>& done) = 0;
    // Opens the port by name (std::runtime_error naming it when there is none); the bytes the
    // far end sends from now on go to bytes, and lost is called once if the port goes away.
    virtual void open(const std::string& port, BytesFn bytes, LostFn lost) = 0;
    virtual void close() = 0;
    // Sends n bytes to the far end; false when the port is not open or went away.
    virtual bool write(const uint8_t* p, size_t n) = 0;
    // Called before every step with the virtual time (the host's periodic work: keepalives).
    virtual void on_tick(std::function<void(double now_s)> tick) = 0;
};

}  // namespace gl::link
