// hal::System of the emulated board: the reset cause the firmware reads at boot and the
// watchdog. With the watchdog armed, the board resets (the firmware is rebuilt and begin()
// runs again with reset cause `watchdog`) when the firmware has not kicked it for the timeout
// in board time; EmulatedBoard does the resetting, SimSystem only keeps the books.
#pragma once
#include <cstdint>

#include "core/hal.h"

namespace gl::emu {

class SimSystem final : public hal::System {
public:
    explicit SimSystem(hal::ResetCause cause = hal::ResetCause::power_on) : cause_(cause) {}

    hal::ResetCause reset_cause() const override { return cause_; }
    bool emulated() const override { return true; }
    void watchdog_kick() override {
        ++kicks_;
        kicked_since_check_ = true;
    }

    void set_reset_cause(hal::ResetCause c) { cause_ = c; }
    uint64_t kicks() const { return kicks_; }

    void arm_watchdog(uint32_t timeout_us) { timeout_us_ = timeout_us; }
    uint32_t watchdog_timeout_us() const { return timeout_us_; }  // 0 = disarmed
    // Called by the board loop at board time now_us; true when the watchdog bites.
    bool watchdog_expired(uint64_t now_us);
    // After a reset: restart the timeout window from now_us.
    void restart_window(uint64_t now_us) {
        last_kick_us_ = now_us;
        kicked_since_check_ = false;
    }

private:
    hal::ResetCause cause_;
    uint64_t kicks_ = 0;
    uint32_t timeout_us_ = 0;
    uint64_t last_kick_us_ = 0;
    bool kicked_since_check_ = false;
};

}  // namespace gl::emu
