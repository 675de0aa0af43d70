// The clock a session waits on while it is paused: seconds that pass (monotonic) and the
// wall-clock time the journal and the status file show. A board + webcam session uses the
// steady clock; the sim world passes its virtual clock, and tests a scripted one, so a pause
// of an hour passes in no time.
#pragma once
#include <chrono>
#include <string>
#include <thread>
#include "trainer/wall_time.h"

namespace gl::trainer {

class Clock {
public:
    virtual ~Clock() = default;
    virtual double now_s() = 0;  // monotonic seconds (any origin)
    virtual void sleep_s(double seconds) = 0;
    virtual std::string wall_time() { return utc_timestamp(); }
};

class SteadyClock final : public Clock {
public:
    double now_s() override {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    }
    void sleep_s(double seconds) override {
        if (seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    }
};

}  // namespace gl::trainer
