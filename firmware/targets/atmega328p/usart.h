// USART0 at 115200 baud (U2X, UBRR 16: 117647 baud, +2.1 %, the rate every Arduino bootloader and
// USB bridge uses), 8N1, with interrupt-driven ring buffers. In: 48 bytes (47 usable): the host
// sends one command at a time (its link client serialises them, keep-alive PINGs included), the
// longest is SET_GAIT at 30 bytes on the wire (main.cpp checks it), and poll() reads the ring far
// more often than the 4 ms it takes to fill, except while it executes a long command (SET_GAIT's
// path check, ~110 ms; SAVE_CALIBRATION's EEPROM writes, up to ~460 ms). A byte that finds the
// ring full is lost and counted, and so is one the receiver itself overran (DOR0); the firmware
// reports the count to the host (EVENT rx_overrun). Out: 64 bytes: the largest frame the
// firmware sends (TELEMETRY, ~44 bytes encoded) fits whole; the firmware drops a frame it cannot
// queue whole, and the host's retransmission recovers a dropped reply. 128 bytes out would be
// kinder, but the chip's 2 KB of RAM is already short for the core's stack (see the AVR notes
// in docs).
// The handlers move one byte and return: they never delay a servo edge (servo_frame.h).
#pragma once
#include <stddef.h>
#include <stdint.h>
#include "hal.h"

namespace gl {
namespace avr {

constexpr uint32_t kBaud = 115200;
constexpr uint8_t kUartRxSize = 48;  // not a power of two (64 would take RAM the stack needs): wraps with a compare
constexpr uint8_t kUartTxSize = 64;  // a power of two: wraps with a mask

class Usart0 {
public:
    void begin();
    // hal::Uart's calls (bound at compile time: core/hal.h, bound_board.h).
    size_t read(uint8_t* buf, size_t max);
    size_t write(const uint8_t* buf, size_t n);
    size_t write_space() const;
    uint16_t take_rx_lost();  // bytes lost since the last call (ring full or DOR0), saturating

    void on_rx();    // USART_RX handler body
    void on_udre();  // USART_UDRE handler body

private:
    void count_lost();
    // No initialisers: the one object is a static, zero before main() (an initialiser of these
    // volatile members would make it start-up code).
    volatile uint8_t rx_head_, rx_tail_;  // head written by the handler, tail by read()
    volatile uint8_t tx_head_, tx_tail_;  // head written by write(), tail by the handler
    volatile uint16_t rx_lost_;           // counted by the handler, taken (and zeroed) by take_rx_lost()
    // The rings last: the indices above stay within the AVR's 0..63 displacement from this.
    uint8_t rx_[kUartRxSize];
    uint8_t tx_[kUartTxSize];
};

Usart0& usart0();

}  // namespace avr
}  // namespace gl
