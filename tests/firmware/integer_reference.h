// Shared by the firmware tests that check the control tick's integer paths against their
// float/double definitions (spec §3-4): reference gait, constants, a fake INA219 bus.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/hal.h"
#include "core/types.h"

namespace gl {
namespace reference {

constexpr double kPi = 3.14159265358979323846;

inline double frac(double x) { return x - std::floor(x); }

// The paper's best active-back gait (Masuri et al. 2020) in the firmware's float form.
inline Gait paper_active() {
    return Gait{790.0f, {0.58f, 0.13f, 0.13f, 0.20f, 0.08f}, {0.56f, 0.30f, 0.43f, 0.52f, 0.50f}, 35.0f};
}

// Hooks a fake I2C bus to an Ina219 so begin() sets the default 3.2 A calibration: register
// writes are stored, reads return what was written.
struct EchoBus final : hal::I2c {
    uint16_t regs[6] = {};
    uint8_t ptr = 0;
    hal::I2cStatus transfer(uint8_t, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) override {
        if (tx_len >= 1) ptr = tx[0];
        if (tx_len == 3) regs[ptr] = static_cast<uint16_t>(tx[1] << 8 | tx[2]);
        if (rx_len == 2) {
            rx[0] = static_cast<uint8_t>(regs[ptr] >> 8);
            rx[1] = static_cast<uint8_t>(regs[ptr]);
        }
        return hal::I2cStatus::ok;
    }
};

}  // namespace reference
}  // namespace gl
