#include "ina219_twi_slave.h"

#include <avr_twi.h>
#include <sim_avr.h>
#include <sim_io.h>
#include <sim_irq.h>

namespace gl::hil {

namespace {
const char* kIrqNames[2] = {"8>ina219.out", "32<ina219.in"};
}

Ina219TwiSlave::Ina219TwiSlave(avr_t* avr, emu::Ina219Model& model, uint8_t addr7) : model_(model), addr7_(addr7) {
    irq_ = avr_alloc_irq(&avr->irq_pool, 0, 2, kIrqNames);
    avr_irq_register_notify(irq_ + TWI_IRQ_OUTPUT, &Ina219TwiSlave::on_master, this);
    avr_connect_irq(irq_ + TWI_IRQ_INPUT, avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
    avr_connect_irq(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), irq_ + TWI_IRQ_OUTPUT);
}

void Ina219TwiSlave::on_master(avr_irq_t*, uint32_t value, void* self) {
    static_cast<Ina219TwiSlave*>(self)->handle(value);
}

void Ina219TwiSlave::reply(uint8_t msg, uint8_t data) {
    avr_raise_irq(irq_ + TWI_IRQ_INPUT, avr_twi_irq_msg(msg, selected_, data));
}

void Ina219TwiSlave::handle(uint32_t value) {
    avr_twi_msg_irq_t v;
    v.u.v = value;
    const uint8_t msg = v.u.twi.msg;
    if (msg & TWI_COND_STOP) {
        selected_ = 0;
        wlen_ = 0;
    }
    if (msg & TWI_COND_START) {
        // START (or repeated START) carrying the address byte.
        selected_ = 0;
        wlen_ = 0;
        rpos_ = 2;
        if ((v.u.twi.addr >> 1) != addr7_) return;
        bool read = v.u.twi.addr & 1;
        bool ack = read ? model_.present() : model_.on_write(nullptr, 0);
        if (!ack) return;  // no ACK: the master sees an address NACK
        selected_ = v.u.twi.addr;
        ++transactions_;
        reply(TWI_COND_ACK, 1);
        return;
    }
    if (!selected_) return;
    if (msg & TWI_COND_WRITE) {
        // The model judges whole writes ([reg] or [reg, msb, lsb]); ACK each byte the way the
        // part would: the pointer byte if the register exists, the third byte if writable.
        bool ack = false;
        if (wlen_ < 3) {
            wbuf_[wlen_++] = v.u.twi.data;
            if (wlen_ == 1 || wlen_ == 3) ack = model_.on_write(wbuf_, wlen_);
            else ack = model_.present() && !model_.nacking();
        }
        reply(TWI_COND_ACK, ack ? 1 : 0);
        return;
    }
    if (msg & TWI_COND_READ) {
        if (rpos_ >= 2) {
            rok_ = model_.on_read(rbuf_, 2);  // the model repeats the register on long reads
            rpos_ = 0;
        }
        uint8_t b = rok_ ? rbuf_[rpos_] : 0xFF;
        ++rpos_;
        reply(TWI_COND_READ, b);
    }
}

}  // namespace gl::hil
