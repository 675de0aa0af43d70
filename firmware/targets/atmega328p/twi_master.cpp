#include "twi_master.h"
#include "barrier.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/twi.h>
#include "servo_frame.h"

namespace gl {
namespace avr {

namespace {
TwiMaster g_twi;
constexpr uint8_t kRun = _BV(TWINT) | _BV(TWEN) | _BV(TWIE);
}  // namespace

TwiMaster& twi_master() { return g_twi; }

void TwiMaster::begin() {
    PORTC |= _BV(PC4) | _BV(PC5);                   // weak internal pull-ups (the INA219 board has real ones)
    TWSR = 0;                                       // prescaler 1
    TWBR = (uint8_t)(((F_CPU / kTwiHz) - 16) / 2);  // 12 at 16 MHz
    TWCR = _BV(TWEN);
}

void TwiMaster::finish(hal::I2cStatus status) {
    status_ = status;
    TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO);  // stop, interrupt off
    busy_ = 0;
}

void TwiMaster::reset_unit() {
    // Resetting the TWI unit releases SDA/SCL and forgets the transaction.
    TWCR = 0;
    busy_ = 0;
    TWCR = _BV(TWEN);
}

namespace {
// Spins while (v & mask) != 0, for at most kTwiTimeoutUs: true when it gave up. One copy of the
// timed wait for the stop and for a transfer.
__attribute__((noinline)) bool wait_while(volatile uint8_t& v, uint8_t mask) {
    const uint32_t t0 = servo_frame().micros();
    while (v & mask) {
        if (servo_frame().micros() - t0 > kTwiTimeoutUs) return true;
    }
    return false;
}
}  // namespace

void TwiMaster::wait_for_stop() {
    // A stop from the previous transaction may still be on the bus.
    wait_while(TWCR, _BV(TWSTO));
}

void TwiMaster::launch(uint8_t addr7, const uint8_t* tx, uint8_t tx_len, uint8_t* rx, uint8_t rx_len,
                       uint8_t reads_left) {
    wait_for_stop();
    addr_ = addr7;
    tx_ = tx;
    rx_ = rx;
    tx_len_ = tx_len;
    rx_len_ = rx_len;
    reads_left_ = reads_left;
    tx_i_ = 0;
    rx_i_ = 0;
    status_ = hal::I2cStatus::ok;
    compiler_barrier();  // the transaction is set up before the handler can run
    busy_ = 1;
    TWCR = kRun | _BV(TWSTA);
}

hal::I2cStatus TwiMaster::transfer(uint8_t addr7, const uint8_t* tx, size_t tx_len, uint8_t* rx, size_t rx_len) {
    // Either length above 255 or both zero: their OR outside [1, 255].
    if ((size_t)((tx_len | rx_len) - 1) > 254) return hal::I2cStatus::bus_error;
    if (busy_) return hal::I2cStatus::busy;  // background reads still running
    launch(addr7, tx, (uint8_t)tx_len, rx, (uint8_t)rx_len, 0);
    if (wait_while(busy_, 0xFF)) {
        reset_unit();
        return hal::I2cStatus::timeout;
    }
    return reads_status();
}

bool TwiMaster::start_reads(uint8_t addr7, const uint8_t* regs, uint8_t n, uint8_t each, uint8_t* rx) {
    if (busy_ || n == 0 || each == 0) return false;
    launch(addr7, regs, 1, rx, each, (uint8_t)(n - 1));  // the stop before is normally long over
    return true;
}

hal::I2cStatus TwiMaster::reads_status() {
    if (busy_) return hal::I2cStatus::busy;
    compiler_barrier();  // the handler's results are read after busy_ fell
    return status_;
}

void TwiMaster::cancel_reads() {
    if (!busy_) return;
    reset_unit();
    status_ = hal::I2cStatus::timeout;
}

void TwiMaster::on_twi() {
    const uint8_t after_address = addr_phase_;  // this status answers the address byte
    addr_phase_ = 0;
    hal::I2cStatus done;  // how the transaction ended, if this status ends it
    const uint8_t status = TW_STATUS;
    switch (status) {
    case TW_START:
    case TW_REP_START:
        TWDR = (uint8_t)((uint8_t)(addr_ << 1) | (uint8_t)(tx_i_ < tx_len_ ? TW_WRITE : TW_READ));
        TWCR = kRun;
        addr_phase_ = 1;
        return;
    case TW_MT_SLA_ACK:
    case TW_MT_DATA_ACK: {
        const uint8_t i = tx_i_;  // read once (only this handler moves it while busy_)
        if (i < tx_len_) {
            TWDR = tx_[i];
            tx_i_ = (uint8_t)(i + 1);
            TWCR = kRun;
            return;
        }
    }
        if (rx_len_) {
            TWCR = kRun | _BV(TWSTA);  // repeated start into the read phase
            return;
        }
        done = hal::I2cStatus::ok;
        break;
    case TW_MT_SLA_NACK:
    case TW_MR_SLA_NACK: done = hal::I2cStatus::nack_address; break;
    case TW_MT_DATA_NACK:
        // simavr reports the address byte of a write with the data status codes; a NACK right
        // after the address is an address NACK whatever the code says.
        done = after_address ? hal::I2cStatus::nack_address : hal::I2cStatus::nack_data;
        break;
    case TW_MR_SLA_ACK:
        TWCR = rx_len_ > 1 ? (uint8_t)(kRun | _BV(TWEA)) : kRun;  // NACK the last byte
        return;
    case TW_MR_DATA_ACK:
    case TW_MR_DATA_NACK:
        // One copy of the byte's store for both (the NACKed byte is a read's last).
        {
            const uint8_t i = rx_i_;  // read once, as tx_i_
            rx_[i] = TWDR;
            rx_i_ = (uint8_t)(i + 1);
            if (status == TW_MR_DATA_ACK) {
                // i + 2 <= rx_len_ <= 255: no 8-bit wrap.
                TWCR = (uint8_t)(i + 2) < rx_len_ ? (uint8_t)(kRun | _BV(TWEA)) : kRun;
                return;
            }
        }
        if (reads_left_) {
            // The next register read of start_reads(), after a repeated start.
            reads_left_ = (uint8_t)(reads_left_ - 1);
            tx_ = tx_ + 1;
            rx_ = rx_ + rx_len_;
            tx_i_ = 0;
            rx_i_ = 0;
            TWCR = kRun | _BV(TWSTA);
            return;
        }
        done = hal::I2cStatus::ok;
        break;
    default:  // arbitration lost, bus error, unexpected state
        done = hal::I2cStatus::bus_error;
        break;
    }
    finish(done);  // one copy for every way a transaction ends
}

}  // namespace avr
}  // namespace gl

// The handler runs a few dozen cycles with interrupts off (TWINT stays set until it is written,
// so it cannot re-enable them earlier); servo edges tolerate that because they wake 32 us early.
// The object's address hidden from the optimiser: its members are then reached from a pointer
// register in 2-byte loads and stores instead of 4-byte absolute ones.
ISR(TWI_vect) {
    gl::avr::TwiMaster* t = &gl::avr::twi_master();
    __asm__("" : "+e"(t));
    t->on_twi();
}
