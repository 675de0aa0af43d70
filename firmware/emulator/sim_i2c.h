// hal::I2c of the emulated board: routes each transaction to the device model attached at its
// 7-bit address; an address with no device NACKs, like an empty bus. Timeouts (a slave holding
// SCL low, a glitched bus) can be injected for tests.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <random>

#include "core/hal.h"

namespace gl::emu {

// A device on the bus, seen through the two callbacks of Ina219Model-style models:
// on_write(data, n) (n == 0: address phase only) and on_read(data, n); false means NACK.
struct I2cDevice {
    std::function<bool(const uint8_t*, size_t)> on_write;
    std::function<bool(uint8_t*, size_t)> on_read;
};

class SimI2c final : public hal::I2c {
public:
    hal::I2cStatus transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) override;

    void attach(uint8_t addr7, I2cDevice device) { devices_[addr7] = std::move(device); }
    template <class Model>
    void attach_model(uint8_t addr7, Model& m) {
        attach(addr7, I2cDevice{[&m](const uint8_t* d, size_t n) { return m.on_write(d, n); },
                                [&m](uint8_t* d, size_t n) { return m.on_read(d, n); }});
    }
    void detach(uint8_t addr7) { devices_.erase(addr7); }

    // The next n transfers time out (whatever the address).
    void inject_timeouts(uint32_t n) { forced_timeouts_ = n; }
    // Each transfer times out with this probability (seeded, reproducible).
    void set_timeout_probability(double p, uint64_t seed) {
        timeout_p_ = p;
        rng_.seed(seed);
    }

    uint64_t transfers() const { return transfers_; }
    uint64_t timeouts() const { return timeouts_; }
    uint64_t nacks() const { return nacks_; }

private:
    std::map<uint8_t, I2cDevice> devices_;
    uint32_t forced_timeouts_ = 0;
    double timeout_p_ = 0.0;
    std::mt19937_64 rng_{1};
    uint64_t transfers_ = 0;
    uint64_t timeouts_ = 0;
    uint64_t nacks_ = 0;
};

}  // namespace gl::emu
