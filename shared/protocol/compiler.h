// Compiler attributes of the firmware world that not every compiler of the tree knows.
//
// GL_NOCLONE: GCC's noclone, on functions whose copy specialised to the MCU's one object would
// reach every member by a 4-byte absolute address instead of a displacement from a pointer; it
// steers avr-gcc's code size and nothing else. Clang (the fuzz build, clang-tidy) has no such
// attribute and gets nothing, so no build needs to ignore unknown attributes.
#pragma once

#if defined(__has_attribute)
#if __has_attribute(noclone)
#define GL_NOCLONE __attribute__((noclone))
#endif
#endif
#ifndef GL_NOCLONE
#define GL_NOCLONE
#endif
