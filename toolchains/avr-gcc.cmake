# CMake toolchain file for the ATmega328P (Arduino Uno / Nano, 16 MHz) with Debian's gcc-avr 5.4
# and avr-libc. Use with -DGAITLAB_TARGET=avr (the `avr` preset sets both).
#
# The firmware world is freestanding C++14: avr-gcc ships no libstdc++, so only the C headers of
# avr-libc exist. CMake's compiler checks try to link a host-style program; a static library
# check avoids needing a linker script or startup files for that probe.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

find_program(AVR_GCC avr-gcc REQUIRED)
find_program(AVR_GXX avr-g++ REQUIRED)
find_program(AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)
find_program(AVR_NM avr-nm REQUIRED)
# LTO needs the plugin-aware archiver, or static libraries hold no usable code.
find_program(AVR_GCC_AR avr-gcc-ar REQUIRED)
find_program(AVR_GCC_RANLIB avr-gcc-ranlib REQUIRED)
set(CMAKE_AR ${AVR_GCC_AR} CACHE FILEPATH "")
set(CMAKE_RANLIB ${AVR_GCC_RANLIB} CACHE FILEPATH "")
set(CMAKE_C_COMPILER_AR ${AVR_GCC_AR} CACHE FILEPATH "")
set(CMAKE_CXX_COMPILER_AR ${AVR_GCC_AR} CACHE FILEPATH "")
set(CMAKE_C_COMPILER_RANLIB ${AVR_GCC_RANLIB} CACHE FILEPATH "")
set(CMAKE_CXX_COMPILER_RANLIB ${AVR_GCC_RANLIB} CACHE FILEPATH "")
set(CMAKE_C_COMPILER ${AVR_GCC})
set(CMAKE_CXX_COMPILER ${AVR_GXX})
set(CMAKE_ASM_COMPILER ${AVR_GCC})
set(CMAKE_OBJCOPY ${AVR_OBJCOPY} CACHE FILEPATH "")

set(GAITLAB_AVR_MCU "atmega328p" CACHE STRING "avr-gcc -mmcu value")
set(GAITLAB_AVR_F_CPU "16000000UL" CACHE STRING "CPU clock in Hz (F_CPU)")

# Always on: -Os, section GC, shared prologues (-mcall-prologues) and linker relaxation keep the
# image small; -fno-threadsafe-statics and the no-EH / no-RTTI flags are mandatory without a C++
# runtime.
set(_gl_avr_common "-mmcu=${GAITLAB_AVR_MCU} -DF_CPU=${GAITLAB_AVR_F_CPU} -ffunction-sections -fdata-sections -mcall-prologues")
set(CMAKE_C_FLAGS_INIT "${_gl_avr_common}")
set(CMAKE_CXX_FLAGS_INIT "${_gl_avr_common} -std=gnu++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mmcu=${GAITLAB_AVR_MCU} -Os -mcall-prologues -Wl,--gc-sections -Wl,--relax")

# Size flags, each measured on gaitlab_fw / gaitlab_bringup (docs/avr.md, "Compiler flags").
# They are given to the compiler and to the link (LTO optimises again at link time).
set(_gl_avr_opt "")
# Whole-program optimisation: -1.5 KB flash, -5 % tick cycles. Needs avr-gcc-ar (above) and the
# compiler barriers of the target layer; the HIL suite checks the stack (>= 128 B never touched).
# -DGAITLAB_AVR_LTO=OFF to rule it out when something behaves differently.
set(GAITLAB_AVR_LTO ON CACHE BOOL "link-time optimisation of the AVR images")
if(GAITLAB_AVR_LTO)
  string(APPEND _gl_avr_opt " -flto")
endif()
# Stack guard for inlining (LTO above all): once a frame exceeds 32 B, an inline may at most
# double it. Without it LTO inlines the command handlers into Firmware::poll() and main (frames
# of 192 B and 140 B): stack high-water 557 B instead of 439 B, 114 B never touched (the HIL
# suite wants >= 128 B). Also -790 B flash.
string(APPEND _gl_avr_opt " --param large-stack-frame=32 --param large-stack-frame-growth=100")
# Inline only what shrinks the caller (at -Os the small-function inliner also inlines calls that
# grow it, worst under LTO): -410 B flash, -11 B stack, tick unchanged.
string(APPEND _gl_avr_opt " -fno-inline-small-functions")
# Hoisting loop invariants ties up registers the AVR then spills: -130 B flash, tick unchanged.
string(APPEND _gl_avr_opt " -fno-move-loop-invariants")
# GCSE trades size for little speed on the AVR: -470 B flash (bring-up -70 B). Re-enabled for
# the target layer (firmware/targets/atmega328p), whose edge handler timing it would worsen.
string(APPEND _gl_avr_opt " -fno-gcse")
# Switch conversion builds CSWTCH lookup tables in .rodata, which avr-gcc keeps in RAM: -10 B RAM
# (bring-up) for +20 B flash; RAM is the tighter budget.
string(APPEND _gl_avr_opt " -fno-tree-switch-conversion")
# Defensive (byte/word punning in drivers and serialisers); costs +-20 B flash.
string(APPEND _gl_avr_opt " -fno-strict-aliasing")
# Enums without a fixed underlying type take 1 byte. Every firmware enum is ": uint8_t" today
# (0 B). No stored or transmitted layout depends on enum size: EEPROM records are serialised
# field by field, and the wire structs the AVR copies as their wire image hold fixed-width
# integers only (static_asserts in shared/protocol/messages.cpp check each struct's size).
string(APPEND _gl_avr_opt " -fshort-enums")
# Outgoing stack arguments stored into the frame instead of pushed and popped around each call
# (smaller code).
string(APPEND _gl_avr_opt " -maccumulate-args")
# The second CSE pass after the loop optimisers mostly trades registers for re-loads the AVR
# then spills (smaller code with the flag above).
string(APPEND _gl_avr_opt " -fno-rerun-cse-after-loop")
# Shrink-wrapping duplicates register saves onto the paths that need them; with the shared
# prologues (-mcall-prologues) one save per function is smaller (-22 B flash).
string(APPEND _gl_avr_opt " -fno-shrink-wrap")
# For experiments: appended after the flags above, so "-fgcse" or "-fno-lto" undoes one of them.
set(GAITLAB_AVR_EXTRA_FLAGS "" CACHE STRING "extra avr-gcc flags, compile and link (experiments)")
if(GAITLAB_AVR_EXTRA_FLAGS)
  string(APPEND _gl_avr_opt " ${GAITLAB_AVR_EXTRA_FLAGS}")
endif()

# Every build type optimises for size with the flags above: the budget check (16 KB flash) is
# made on this image. These are cache entries, not *_INIT values, because CMake's GNU compiler
# module appends -O2/-O3 to the *_INIT strings (and the last -O wins); FORCE so an existing build
# directory (e.g. the HIL build's nested avr-firmware) picks up a change of this file.
foreach(_gl_cfg RELEASE RELWITHDEBINFO MINSIZEREL DEBUG)
  set(_gl_dbg "")
  if(_gl_cfg MATCHES "RELWITHDEBINFO|DEBUG")
    set(_gl_dbg " -g")
  endif()
  set(_gl_ndebug " -DNDEBUG")
  if(_gl_cfg STREQUAL "DEBUG")
    set(_gl_ndebug "")
  endif()
  set(CMAKE_C_FLAGS_${_gl_cfg} "-Os${_gl_dbg}${_gl_ndebug}${_gl_avr_opt}" CACHE STRING "" FORCE)
  set(CMAKE_CXX_FLAGS_${_gl_cfg} "-Os${_gl_dbg}${_gl_ndebug}${_gl_avr_opt}" CACHE STRING "" FORCE)
  set(CMAKE_EXE_LINKER_FLAGS_${_gl_cfg} "-Os${_gl_dbg}${_gl_avr_opt}" CACHE STRING "" FORCE)
endforeach()

set(CMAKE_EXECUTABLE_SUFFIX ".elf")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
