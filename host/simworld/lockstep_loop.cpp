#include "simworld/lockstep_loop.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "emulated_board.h"

namespace gl::simworld {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

LockstepLoop::LockstepLoop(const SimWorldOptions& options, emu::EmulatedBoard& board, twin::Twin& twin,
                           HostSilenceGuard& guard, Experimenter& experimenter, FaultInjector& faults,
                           VisionPipeline* vision, PoseQueue& poses, VirtualClock& clock, LoopReport& report,
                           const std::atomic<bool>& stop)
    : opt_(options),
      board_(board),
      twin_(twin),
      guard_(guard),
      experimenter_(experimenter),
      faults_(faults),
      vision_(vision),
      poses_(poses),
      clock_(clock),
      report_(report),
      stop_(stop),
      step_us_(static_cast<uint64_t>(std::llround(options.timestep_s * 1e6))) {
    board_.ina219().set_current_source([this](uint64_t) { return static_cast<float>(current_ma_); });
}

void LockstepLoop::apply_reset() {
    if (experimenter_.apply_pending(stats_)) report_.publish_led(twin_.led_pose());
}

void LockstepLoop::apply_operator() { faults_.apply_requests(board_.now_us() * 1e-6, stats_); }

void LockstepLoop::publish_stats() {
    const auto& uart = board_.uart();
    stats_.to_board_dropped = uart.rx_faults().dropped();
    stats_.to_board_corrupted = uart.rx_faults().corrupted();
    stats_.to_host_dropped = uart.tx_faults().dropped();
    stats_.to_host_corrupted = uart.tx_faults().corrupted();
    stats_.battery_soc = twin_.battery_soc();
    stats_.battery_used_mah = twin_.battery_used_mah();
    stats_.battery_v = twin_.battery_voltage_v();
    stats_.bus_v = twin_.bus_voltage_v();
    report_.publish_stats(stats_);
}

void LockstepLoop::run() {
    begin();
    while (!stop_.load(std::memory_order_relaxed)) step();
}

void LockstepLoop::begin() {
    guard_.begin(board_.now_us());
    origin_ = Clock::now() - std::chrono::microseconds(board_.now_us());
}

void LockstepLoop::step() {
    uint16_t pulses[9];
    apply_reset();
    uint64_t now = board_.now_us();
    guard_.before_step(now, stats_);
    const auto t0 = Clock::now();
    board_.advance_us(step_us_);
    const auto t1 = Clock::now();
    now = board_.now_us();
    guard_.after_step(now, stats_);
    for (uint8_t ch = 0; ch < 9; ++ch) pulses[ch] = board_.servos().commanded_us(ch);
    twin_.set_servo_pulses(pulses);
    twin_.step(opt_.timestep_s);
    current_ma_ = twin_.servo_current_ma();
    board_.ina219().set_supply_v(static_cast<float>(twin_.bus_voltage_v()));
    faults_.after_step(now * 1e-6, stats_);
    const auto t2 = Clock::now();
    stats_.board_s += seconds(t1 - t0);
    stats_.physics_s += seconds(t2 - t1);
    ++stats_.physics_steps;
    clock_.set_us(now);
    if (vision_) {
        const double t = now * 1e-6;
        if (t + 1e-9 >= next_frame_k_ * vision_->frame_period_s()) {
            const twin::LedPose p = twin_.led_pose();
            report_.publish_led(p);
            const double spent = vision_->submit({t, p.x_mm, p.y_mm, faults_.camera_blind(t)});
            (vision_->threaded() ? stats_.vision_wait_s : stats_.vision_inline_s) += spent;
            ++next_frame_k_;
        }
    } else if ((stats_.physics_steps & 15) == 0) {
        report_.publish_led(twin_.led_pose());
        poses_.clock_moved();
    }
    if (opt_.realtime) {
        const auto t3 = Clock::now();
        std::this_thread::sleep_until(origin_ + std::chrono::microseconds(now));
        stats_.pace_wait_s += seconds(Clock::now() - t3);
    }
    if ((stats_.physics_steps & 63) == 0) {
        experimenter_.check(stats_);
        publish_stats();
    }
}

}  // namespace gl::simworld
