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

# -Os, section GC, shared prologues (-mcall-prologues) and relaxation keep the image small;
# -fno-threadsafe-statics and the no-EH / no-RTTI flags are mandatory without a C++ runtime.
# LTO (with avr-gcc-ar below) would save ~13 % more flash, but it inlines the core's large
# stack frames into one another and the firmware then overflows the 2 KB of RAM at boot.
set(_gl_avr_common "-mmcu=${GAITLAB_AVR_MCU} -DF_CPU=${GAITLAB_AVR_F_CPU} -ffunction-sections -fdata-sections -mcall-prologues")
set(CMAKE_C_FLAGS_INIT "${_gl_avr_common}")
set(CMAKE_CXX_FLAGS_INIT "${_gl_avr_common} -std=gnu++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mmcu=${GAITLAB_AVR_MCU} -Os -mcall-prologues -Wl,--gc-sections -Wl,--relax")
# Every build type optimises for size: the budget check (16 KB flash) is made on this image.
# These are cache entries, not *_INIT values, because CMake's GNU compiler module appends -O2/-O3
# to the *_INIT strings (and the last -O wins).
set(CMAKE_C_FLAGS_RELEASE "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELEASE "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-Os -g -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-Os -g -DNDEBUG" CACHE STRING "")
set(CMAKE_C_FLAGS_MINSIZEREL "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_MINSIZEREL "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_C_FLAGS_DEBUG "-Os -g" CACHE STRING "")
set(CMAKE_CXX_FLAGS_DEBUG "-Os -g" CACHE STRING "")

set(CMAKE_EXECUTABLE_SUFFIX ".elf")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
