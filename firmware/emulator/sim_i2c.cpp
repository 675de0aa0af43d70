#include "sim_i2c.h"

namespace gl::emu {

hal::I2cStatus SimI2c::transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) {
    ++transfers_;
    if (forced_timeouts_ > 0 ||
        (timeout_p_ > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < timeout_p_)) {
        if (forced_timeouts_ > 0) --forced_timeouts_;
        ++timeouts_;
        return hal::I2cStatus::timeout;
    }
    const auto it = devices_.find(addr7);
    auto nack = [this](hal::I2cStatus s) {
        ++nacks_;
        return s;
    };
    if (it == devices_.end()) return nack(hal::I2cStatus::nack_address);
    I2cDevice& dev = it->second;
    if (tx_len > 0 || rx_len == 0) {
        // Write phase (also a bare address probe when both lengths are 0).
        if (!dev.on_write(nullptr, 0)) return nack(hal::I2cStatus::nack_address);
        if (tx_len > 0 && !dev.on_write(tx, tx_len)) return nack(hal::I2cStatus::nack_data);
    }
    if (rx_len > 0) {
        // Repeated start with the read bit: the device must ACK its address again.
        if (!dev.on_read(rx, rx_len)) return nack(hal::I2cStatus::nack_address);
    }
    return hal::I2cStatus::ok;
}

}  // namespace gl::emu
