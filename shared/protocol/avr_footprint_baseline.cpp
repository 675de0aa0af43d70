// avr_footprint.cpp's I/O loop without the protocol (each byte received is sent back): the
// start-up code, the vector table and the loop, to subtract from that image.
#include <avr/io.h>
#include <stdint.h>

int main() {
    for (;;) {
        while (!(UCSR0A & _BV(RXC0))) {
        }
        const uint8_t b = UDR0;
        while (!(UCSR0A & _BV(UDRE0))) {
        }
        UDR0 = b;
    }
}
