// The places where the core must know it is compiled for the AVR; this header is the core's one
// target conditional (firmware/core is otherwise free of target #ifdefs), each primitive with a
// plain C++ twin for the host that computes the same bits.
//
// Flash tables: the ATmega328P has 2 KB of RAM, and a `const` array is copied into it at start-up
// unless it is marked PROGMEM and read with pgm_read_*. On the host both collapse to array reads.
//
// 16x16 -> 32 products: avr-gcc calls __umulhisi3 (or widens to a 32x32 __mulsi3), and the call
// plus the moves into its fixed registers cost about as much as the four MULs themselves; the
// inline sequence lets the register allocator place the operands.
#pragma once
#include <stdint.h>

#include <string.h>
#if defined(__AVR__)
#include <avr/pgmspace.h>
#define GL_FLASH PROGMEM
namespace gl {
// n bytes of a GL_FLASH object into RAM.
inline void flash_copy(void* dst, const void* src, size_t n) { memcpy_P(dst, src, n); }
inline uint16_t flash_read_u16(const uint16_t* p) { return pgm_read_word(p); }
inline uint8_t flash_read_u8(const uint8_t* p) { return pgm_read_byte(p); }
// Two consecutive entries in one Z+ sequence (one address setup instead of two).
__attribute__((always_inline)) inline void flash_read_u16_pair(const uint16_t* p, uint16_t& first, uint16_t& second) {
    const uint32_t both = pgm_read_dword(p);
    first = static_cast<uint16_t>(both);
    second = static_cast<uint16_t>(both >> 16);
}
__attribute__((always_inline)) inline uint32_t mul_u16(uint16_t a, uint16_t b) {
    uint32_t r;
    // a0 b0 + (a0 b1 + a1 b0) 2^8 + a1 b1 2^16; CLR leaves the carry alone and restores r1 = 0.
    __asm__(
        "mul %A1, %A2\n\t"
        "movw %A0, r0\n\t"
        "mul %B1, %B2\n\t"
        "movw %C0, r0\n\t"
        "mul %A1, %B2\n\t"
        "add %B0, r0\n\t"
        "adc %C0, r1\n\t"
        "clr r1\n\t"
        "adc %D0, r1\n\t"
        "mul %B1, %A2\n\t"
        "add %B0, r0\n\t"
        "adc %C0, r1\n\t"
        "clr r1\n\t"
        "adc %D0, r1"
        : "=&r"(r)
        : "r"(a), "r"(b));
    return r;
}
}  // namespace gl
#else
#define GL_FLASH
namespace gl {
inline void flash_copy(void* dst, const void* src, size_t n) { memcpy(dst, src, n); }
inline uint16_t flash_read_u16(const uint16_t* p) { return *p; }
inline uint8_t flash_read_u8(const uint8_t* p) { return *p; }
inline void flash_read_u16_pair(const uint16_t* p, uint16_t& first, uint16_t& second) {
    first = p[0];
    second = p[1];
}
inline uint32_t mul_u16(uint16_t a, uint16_t b) { return static_cast<uint32_t>(a) * b; }
}  // namespace gl
#endif
