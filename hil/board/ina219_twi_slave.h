// Puts the shared INA219 register model (firmware/emulator/ina219_model.h) on simavr's TWI bus.
// simavr's master sends START(addr), WRITE(byte) and READ requests as IRQ messages; this class
// answers them with ACK/NACK and data exactly as the model decides, so absent/NACKing sensors
// behave on the simulated bus as they would on the wire (a non-driving slave reads as 0xFF).
#pragma once
#include <cstdint>

#include "ina219_model.h"

struct avr_t;
struct avr_irq_t;

namespace gl::hil {

class Ina219TwiSlave {
public:
    Ina219TwiSlave(avr_t* avr, emu::Ina219Model& model, uint8_t addr7 = 0x40);
    emu::Ina219Model& model() { return model_; }
    uint32_t transactions() const { return transactions_; }

private:
    static void on_master(avr_irq_t* irq, uint32_t value, void* self);
    void handle(uint32_t value);
    void reply(uint8_t msg, uint8_t data);

    emu::Ina219Model& model_;
    uint8_t addr7_;
    avr_irq_t* irq_ = nullptr;
    uint8_t selected_ = 0;  // 8-bit address byte of the transaction we are in, 0 = none
    uint8_t wbuf_[4] = {};
    uint8_t wlen_ = 0;
    uint8_t rbuf_[2] = {};
    uint8_t rpos_ = 2;  // next byte of rbuf_ to hand out (2 = refill)
    bool rok_ = true;
    uint32_t transactions_ = 0;
};

}  // namespace gl::hil
