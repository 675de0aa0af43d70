#include "emulated_board.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "core/firmware.h"

namespace gl::emu {
namespace {

std::shared_ptr<ByteTransport> or_memory(std::shared_ptr<ByteTransport> t) {
    return t ? std::move(t) : std::make_shared<MemoryTransport>();
}

}  // namespace

EmulatedBoard::EmulatedBoard(const EmulatorOptions& options, std::shared_ptr<ByteTransport> transport,
                             FirmwareFactory firmware)
    : options_(options),
      transport_(or_memory(std::move(transport))),
      memory_link_(dynamic_cast<MemoryTransport*>(transport_.get())),
      factory_(firmware ? std::move(firmware) : FirmwareFactory(make_real_firmware)),
      clock_(options.clock),
      uart_(*transport_, options.uart),
      ina219_model_(options.shunt_ohm),
      servos_(options.servo),
      ina219_(ina219_model_, servos_, options.power),
      storage_(options.eeprom_path),
      system_(options.reset_cause),
      board_{clock_, uart_, i2c_, servos_, storage_, system_} {
    if (options_.poll_interval_us == 0 || options_.poll_interval_us > kTickPeriodUs)
        throw std::invalid_argument("EmulatorOptions.poll_interval_us = " + std::to_string(options_.poll_interval_us) +
                                    ": must be in [1, " + std::to_string(kTickPeriodUs) + "]");
    ina219_model_.set_present(options_.ina219_present);
    ina219_model_.set_nack(options_.ina219_nack);
    i2c_.attach_model(options_.ina219_address, ina219_model_);
    system_.arm_watchdog(options_.watchdog_timeout_us);
}

EmulatedBoard::~EmulatedBoard() = default;

void EmulatedBoard::boot() {
    if (fw_ || !powered_) return;
    const uint64_t now = clock_.now_us();
    update_devices(now);
    fw_ = factory_(board_);
    fw_->begin();
    next_tick_us_ = now + kTickPeriodUs;
    system_.restart_window(now);
}

void EmulatedBoard::reset(hal::ResetCause cause) {
    fw_.reset();
    servos_.all_limp();
    uart_.clear();
    system_.set_reset_cause(cause);
    ++resets_;
    powered_ = true;
    boot();
}

void EmulatedBoard::power_off() {
    fw_.reset();
    servos_.all_limp();
    uart_.clear();
    powered_ = false;
}

void EmulatedBoard::update_devices(uint64_t now_us) {
    servos_.advance(now_us);
    ina219_.update(now_us);
    uart_.service(now_us);
}

void EmulatedBoard::loop_once(uint64_t now_us) {
    update_devices(now_us);
    if (!fw_) {  // no power
        uart_.clear();
        return;
    }
    fw_->poll();
    ++polls_;
    if (now_us >= next_tick_us_) {
        // A servo frame starts at every kTicksPerServoFrame-th tick of the board's timer, counting
        // the ticks a realtime board dropped as a busy MCU would miss them.
        fw_->tick((ticks_ + late_ticks_) % kTicksPerServoFrame == 0);
        ++ticks_;
        next_tick_us_ += kTickPeriodUs;
    }
    if (system_.watchdog_expired(now_us)) reset(hal::ResetCause::watchdog);
}

void EmulatedBoard::advance_us(uint64_t dt) {
    if (clock_.mode() != ClockMode::stepped)
        throw std::logic_error("EmulatedBoard::advance_us needs a stepped clock (this board runs in realtime)");
    boot();
    const uint64_t end = clock_.now_us() + dt;
    if (!powered_) {
        while (clock_.now_us() < end) {
            const uint64_t next = std::min(clock_.now_us() + options_.poll_interval_us, end);
            clock_.advance_us(next - clock_.now_us());
            update_devices(next);
            uart_.clear();
        }
        return;
    }
    while (clock_.now_us() < end) {
        const uint64_t now = clock_.now_us();
        // The next main-loop pass: one poll interval on, but never past a due tick or the end.
        const uint64_t next = std::min({now + options_.poll_interval_us, next_tick_us_, end});
        clock_.advance_us(next - now);
        loop_once(next);
    }
}

void EmulatedBoard::run_realtime(const std::atomic<bool>& stop) {
    if (clock_.mode() != ClockMode::realtime)
        throw std::logic_error("EmulatedBoard::run_realtime needs a realtime clock (this board is stepped)");
    boot();
    const auto origin = std::chrono::steady_clock::now() - std::chrono::microseconds(clock_.now_us());
    while (!stop.load(std::memory_order_relaxed)) {
        const uint64_t now = clock_.now_us();
        // A host stall (a loaded machine) must not make the firmware run a burst of ticks:
        // skip what is more than two periods late, as a busy MCU would miss timer flags.
        if (now > next_tick_us_ + 2 * kTickPeriodUs) {
            const uint64_t behind = (now - next_tick_us_) / kTickPeriodUs;
            late_ticks_ += behind;
            next_tick_us_ += behind * kTickPeriodUs;
        }
        loop_once(now);
        const uint64_t wake = std::min<uint64_t>(now + options_.poll_interval_us, next_tick_us_);
        std::this_thread::sleep_until(origin + std::chrono::microseconds(wake));
    }
}

}  // namespace gl::emu
