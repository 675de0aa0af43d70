// USART0 at 115200 baud (U2X, UBRR 16: 117647 baud, +2.1 %, the rate every Arduino bootloader and
// USB bridge uses), 8N1, with interrupt-driven 64-byte ring buffers (63 usable bytes each). In:
// the host sends one command at a time and poll() runs far more often than the 5.5 ms the ring
// takes to fill. Out: the largest frame the firmware sends (TELEMETRY, ~44 bytes encoded) fits
// whole; the firmware drops a frame it cannot queue whole, and the host's retransmission
// recovers a dropped reply. 128 bytes out would be kinder, but the chip's 2 KB of RAM is already
// short for the core's stack (see the AVR notes in docs).
// The handlers move one byte and return: they never delay a servo edge (servo_frame.h).
#pragma once
#include <stddef.h>
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

constexpr uint32_t kBaud = 115200;
constexpr uint8_t kUartRxSize = 64;    // powers of two: indices wrap with a mask
constexpr uint8_t kUartTxSize = 64;

class Usart0 final : public hal::Uart {
public:
    void begin();
    size_t read(uint8_t* buf, size_t max) override;
    size_t write(const uint8_t* buf, size_t n) override;
    size_t write_space() const override;
    uint16_t rx_overruns() const { return rx_overruns_; }

    void on_rx();     // USART_RX handler body
    void on_udre();   // USART_UDRE handler body

private:
    volatile uint8_t rx_head_ = 0, rx_tail_ = 0;   // head written by the handler, tail by read()
    volatile uint8_t tx_head_ = 0, tx_tail_ = 0;   // head written by write(), tail by the handler
    volatile uint16_t rx_overruns_ = 0;            // bytes lost because the ring was full
    // The rings last: the indices above stay within the AVR's 0..63 displacement from this.
    uint8_t rx_[kUartRxSize];
    uint8_t tx_[kUartTxSize];
};

Usart0& usart0();

}  // namespace avr
}  // namespace gl
