// The sim world's virtual time as the trainer's Clock: a paused session's hour, a settle wait and
// a trial's pose timeout pass as fast as the world runs (in lock-step mode, by running it).
#pragma once
#include "simworld/sim_world.h"
#include "trainer/session_clock.h"

namespace gl::rig {

class SimClock final : public trainer::Clock {
public:
    explicit SimClock(simworld::SimWorld& w) : w_(w) {}
    double now_s() override { return w_.time_s(); }
    void sleep_s(double s) override { w_.wait_until(w_.time_s() + s); }

private:
    simworld::SimWorld& w_;
};

}  // namespace gl::rig
