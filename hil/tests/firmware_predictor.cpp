#include "firmware_predictor.h"

#include <cstring>

#include "protocol/frame.h"

namespace gl::hil::test {

size_t FirmwarePredictor::Uart::read(uint8_t* buf, size_t max) {
    size_t n = 0;
    while (n < max && !in.empty()) {
        buf[n++] = in.front();
        in.pop_front();
    }
    return n;
}

hal::I2cStatus FirmwarePredictor::I2c::transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx,
                                                size_t rx_len) {
    if (addr7 != 0x40 || !model.on_write(tx, tx_len)) return hal::I2cStatus::nack_address;
    if (rx_len && !model.on_read(rx, rx_len)) return hal::I2cStatus::nack_data;
    return hal::I2cStatus::ok;
}

bool FirmwarePredictor::Storage::read(uint16_t a, uint8_t* b, uint16_t n) {
    if (a + n > mem.size()) return false;
    std::memcpy(b, mem.data() + a, n);
    return true;
}

bool FirmwarePredictor::Storage::write(uint16_t a, const uint8_t* b, uint16_t n) {
    if (a + n > mem.size()) return false;
    std::memcpy(mem.data() + a, b, n);
    return true;
}

FirmwarePredictor::FirmwarePredictor() : board_{clock_, uart_, i2c_, servos_, storage_, system_} {
    i2c_.model.set_truth(200.0f, 5.0f);
    fw_ = std::make_unique<Firmware>(board_);
    fw_->begin();
}

FirmwarePredictor::~FirmwarePredictor() = default;

void FirmwarePredictor::command(const proto::Frame& f) {
    uint8_t buf[proto::kMaxEncodedFrame];
    size_t n = proto::encode_frame(f, buf, sizeof buf);
    uart_.in.insert(uart_.in.end(), buf, buf + n);
    fw_->poll();
}

void FirmwarePredictor::tick(bool frame_start) { fw_->tick(frame_start); }

}  // namespace gl::hil::test
