// The two places where the core must know it is compiled for the AVR; this header is the core's
// one target conditional (firmware/core is otherwise free of target #ifdefs).
//
// Flash tables: the ATmega328P has 2 KB of RAM, and a `const` array is copied into it at start-up
// unless it is marked PROGMEM and read with pgm_read_word. On the host both collapse to a plain
// array read.
//
// Opaque operands: avr-gcc sometimes widens a 16x16 -> 32 product back into a 32x32 __mulsi3
// (about twice the cycles of __umulhisi3); an empty asm that "modifies" the operand hides where
// it came from. On the host it is nothing.
#pragma once
#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define GL_FLASH PROGMEM
#define GL_OPAQUE(v) __asm__("" : "+r"(v))
namespace gl {
inline uint16_t flash_read_u16(const uint16_t* p) { return pgm_read_word(p); }
}  // namespace gl
#else
#define GL_FLASH
#define GL_OPAQUE(v) (void)(v)
namespace gl {
inline uint16_t flash_read_u16(const uint16_t* p) { return *p; }
}  // namespace gl
#endif
