// The lock-step loop of the sim world: one physics step of timestep_s per iteration, all in one
// virtual time base, the board clock:
//   board.advance_us(step) -> commanded pulses -> twin.set_servo_pulses -> twin.step ->
//   twin current and bus voltage -> the emulated INA219 (so the firmware's W is the twin's energy);
// at the first step at or after every camera period k / fps, the twin's LED goes to the vision
// pipeline as a frame job (a blank one while a camera fault blinds it). Before each step a
// pending reset is carried out and the host-silence guard may hold the clock back; after it the
// fault injector acts; realtime paces board time to the wall clock; every 64 steps the
// experimenter checks the robot and the counters are published.
//
// Threads: run() on the loop thread (in lock-step mode, begin() and step() on the host thread that
// waits, SimWorld::run_until); apply_reset() there too, or from the owner while the loop
// thread is not running. The board, the twin, the guard and the counters are that thread's
// alone (the INA219's current source runs inside board.advance_us, on that thread). What other
// threads see goes out through the VirtualClock (board time, every step), the LoopReport
// (counters, LED pose), the VisionPipeline (frame jobs) and the PoseQueue (a wake-up every 16
// steps without camera).
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>

#include "simworld/experimenter.h"
#include "simworld/fault_injector.h"
#include "simworld/host_guard.h"
#include "simworld/pose_queue.h"
#include "simworld/sim_stats.h"
#include "simworld/sim_world.h"
#include "simworld/virtual_clock.h"
#include "simworld/vision_pipeline.h"

namespace gl::simworld {

class LockstepLoop {
public:
    // vision: nullptr with the camera off. stop: the world's stop request. Takes over the
    // board's INA219 current source (the twin's servo current).
    LockstepLoop(const SimWorldOptions& options, emu::EmulatedBoard& board, twin::Twin& twin, HostSilenceGuard& guard,
                 Experimenter& experimenter, FaultInjector& faults, VisionPipeline* vision, PoseQueue& poses,
                 VirtualClock& clock, LoopReport& report, const std::atomic<bool>& stop);

    void run();    // begin(), then step() until stop is set
    void begin();  // the loop starts at the board's time
    // One physics step; throws what the board, the twin or the inline vision throw.
    void step();
    void apply_reset();     // a pending experimenter request, then the new LED pose published
    void apply_operator();  // the operator's pending battery swaps
    void publish_stats();   // the counters (and the supply's state) to the LoopReport

private:
    const SimWorldOptions& opt_;
    emu::EmulatedBoard& board_;
    twin::Twin& twin_;
    HostSilenceGuard& guard_;
    Experimenter& experimenter_;
    FaultInjector& faults_;
    VisionPipeline* vision_;
    PoseQueue& poses_;
    VirtualClock& clock_;
    LoopReport& report_;
    const std::atomic<bool>& stop_;
    const uint64_t step_us_;
    double current_ma_ = 0;  // the twin's servo current of the last step
    uint64_t next_frame_k_ = 0;
    std::chrono::steady_clock::time_point origin_;  // realtime: the wall time of board time 0
    LoopStats stats_;
};

}  // namespace gl::simworld
