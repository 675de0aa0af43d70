// Pin map of the ATmega328P board (Arduino Uno / Nano numbering in brackets).
//
//   servo channel (hal order)   pin        port bit
//   0 LH front  1 LH rear      D2  D3     PD2 PD3
//   2 LF front  3 LF rear      D4  D5     PD4 PD5
//   4 RH front  5 RH rear      D6  D7     PD6 PD7
//   6 RF front  7 RF rear      D8  D9     PB0 PB1
//   8 back                     D10        PB2
//   UART to the host           D0 RX, D1 TX (USART0, via the USB bridge)
//   INA219 (TWI)               A4 SDA, A5 SCL (PC4, PC5)
//   tick-busy debug output     D12 (PB4): high while the control tick runs, so a logic analyser
//                              (or the simavr board) measures the tick cost from its edges
//   status LED                 D13 (PB5)
// The servos sit on plain GPIO: only two pins of the chip have Timer1 compare outputs, so the
// edges are made by the Timer1 compare interrupt instead (servo_frame.h).
#pragma once
#include <avr/io.h>
#include <stdint.h>

namespace gl {
namespace avr {

constexpr uint8_t kServoPortDMask = 0xFC;  // PD2..PD7 = channels 0..5
constexpr uint8_t kServoPortBMask = 0x07;  // PB0..PB2 = channels 6..8
constexpr uint8_t kTickPinBit = PB4;
constexpr uint8_t kLedPinBit = PB5;

// The pins of a channel as one mask, PORTD's in the low byte and PORTB's in the high one: channel
// c is bit c + 2 (PD2..PD7 for channels 0..5, then PB0..PB2 for 6..8).
inline uint16_t servo_port_mask(uint8_t ch) { return ch < 9 ? (uint16_t)(1u << (ch + 2)) : 0; }

}  // namespace avr
}  // namespace gl
