#include "usart.h"
#include "barrier.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

namespace gl {
namespace avr {

namespace {
Usart0 g_usart;
constexpr uint8_t kTxMask = kUartTxSize - 1;
static_assert((kUartTxSize & kTxMask) == 0, "the transmit ring wraps with a mask");

inline uint8_t rx_next(uint8_t i) { return (uint8_t)(i + 1 == kUartRxSize ? 0 : i + 1); }
}  // namespace

// One more byte lost, for the host (the firmware's EVENT rx_overrun). The firmware takes the
// count at least every ~0.6 s (every 100 ms, or after its longest command: a SAVE_CALIBRATION of
// ~460 ms), in which the line brings at most ~7,000 bytes: the count never reaches 65535, so it
// saturates there as hal::Uart::take_rx_lost() says without a test of its own.
inline void Usart0::count_lost() { rx_lost_ = (uint16_t)(rx_lost_ + 1); }

Usart0& usart0() { return g_usart; }

void Usart0::begin() {
    UCSR0A = _BV(U2X0);
    UBRR0 = (uint16_t)((F_CPU / (8UL * kBaud)) - 1);  // 16 at 16 MHz
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);               // 8N1
    UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

size_t Usart0::read(uint8_t* buf, size_t max) {
    size_t n = 0;
    uint8_t tail = rx_tail_;
    const uint8_t head = rx_head_;
    compiler_barrier();  // the bytes up to head are read after head
    while (n < max && tail != head) {
        buf[n++] = rx_[tail];
        tail = rx_next(tail);
    }
    compiler_barrier();  // ...and before their slots are handed back
    rx_tail_ = tail;
    return n;
}

uint16_t Usart0::take_rx_lost() {
    uint16_t n;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        n = rx_lost_;
        rx_lost_ = 0;
    }
    return n;
}

size_t Usart0::write_space() const { return (size_t)((uint8_t)(tx_tail_ - tx_head_ - 1) & kTxMask); }

size_t Usart0::write(const uint8_t* buf, size_t n) {
    size_t done = 0;
    uint8_t head = tx_head_;
    while (done < n) {
        uint8_t next = (uint8_t)((head + 1) & kTxMask);
        if (next == tx_tail_) break;  // full: the caller decides what to drop
        tx_[head] = buf[done++];
        head = next;
    }
    compiler_barrier();  // the bytes are in the ring before head publishes them
    tx_head_ = head;
    if (done) UCSR0B |= _BV(UDRIE0);
    return done;
}

void Usart0::on_rx() {
    // Interrupts stay off to the end: the handler is a few us, well inside the servo frame's
    // wake lead (servo_frame.h). Reading UDR0 clears the request only if no second byte waits in
    // the receiver's buffer, and when the handler starts late (behind a long servo edge group)
    // one does: a nested run between this one's read of rx_head_ and its store would put both
    // bytes in one slot.
    // The status before the data: reading UDR0 clears DOR0, set when a byte arrived with the
    // receiver's own two-byte buffer full (this handler held off for two byte times) and was lost.
    const uint8_t status = UCSR0A;
    uint8_t c = UDR0;
    uint8_t head = rx_head_;
    uint8_t next = rx_next(head);
    if (status & _BV(DOR0)) count_lost();
    if (next == rx_tail_) {  // full: this byte is lost too
        count_lost();
        return;
    }
    rx_[head] = c;
    compiler_barrier();
    rx_head_ = next;
}

void Usart0::on_udre() {
    uint8_t tail = tx_tail_;
    if (tail == tx_head_) {
        UCSR0B &= (uint8_t)~_BV(UDRIE0);  // nothing left: stop the requests
        return;
    }
    compiler_barrier();
    UDR0 = tx_[tail];  // writing UDR0 clears the request
    tx_tail_ = (uint8_t)((tail + 1) & kTxMask);
}

}  // namespace avr
}  // namespace gl

ISR(USART_RX_vect) { gl::avr::usart0().on_rx(); }
ISR(USART_UDRE_vect) { gl::avr::usart0().on_udre(); }
