// Constant lookup tables in program flash. The ATmega328P has 2 KB of RAM, and a `const` array
// is copied into it at start-up unless it is marked PROGMEM and read with pgm_read_word; on the
// host both collapse to a plain array read.
//
// This header is the core's one target conditional (firmware/core is otherwise free of target
// #ifdefs): everything that needs to know it runs on the AVR goes through GL_FLASH and
// flash_read_u16.
#pragma once
#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define GL_FLASH PROGMEM
namespace gl {
inline uint16_t flash_read_u16(const uint16_t* p) { return pgm_read_word(p); }
}  // namespace gl
#else
#define GL_FLASH
namespace gl {
inline uint16_t flash_read_u16(const uint16_t* p) { return *p; }
}  // namespace gl
#endif
