# ATmega328P target layer and firmware images (configured only with GAITLAB_TARGET=avr, through
# toolchains/avr-gcc.cmake). Each image gets an .elf, a .hex, a size report and a budget check.
include(${CMAKE_CURRENT_LIST_DIR}/budget.cmake)
# ON: an image over budget fails the build (the `avr` preset). The HIL build turns it off so the
# simulated board can still run an oversized image (the chip has 32 KB / 2 KB) and only warns.
option(GAITLAB_ENFORCE_BUDGET "fail the build when an image exceeds the flash/RAM budget" ON)

# The board is bound at compile time (bound_board.h): core/hal.h takes its hal::Board from here,
# for the core and this layer alike (one definition for the whole image).
target_compile_definitions(gaitlab_fw_flags INTERFACE GAITLAB_BOUND_BOARD)
target_include_directories(gaitlab_fw_flags INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(gaitlab_avr_target STATIC
  servo_frame.cpp usart.cpp twi_master.cpp eeprom_storage.cpp system.cpp bound_board.cpp cxx_support.cpp)
target_include_directories(gaitlab_avr_target PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                     ${PROJECT_SOURCE_DIR}/firmware/core)
target_link_libraries(gaitlab_avr_target PUBLIC gaitlab_fw_flags)
# The toolchain's -fno-gcse (smaller core) lengthens the Timer1 edge handler's spin-and-toggle
# path enough to threaten the 1 us pulse-width budget under UART + I2C load. The handlers live
# here, so this layer keeps GCSE (LTO honours per-function flags).
target_compile_options(gaitlab_avr_target PRIVATE -fgcse)

# gaitlab_avr_image(<name> SOURCES ... [LIBS ...]): <name>.elf + <name>.hex + budget check.
function(gaitlab_avr_image name)
  cmake_parse_arguments(I "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${I_SOURCES})
  # Whole objects of the target library: the ISR symbols must not be dropped by the linker.
  target_link_libraries(${name} PRIVATE ${I_LIBS} -Wl,--whole-archive gaitlab_avr_target -Wl,--no-whole-archive gaitlab_fw_flags)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/firmware/core)
  target_link_options(${name} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/firmware SUFFIX ".elf")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O ihex -R .eeprom $<TARGET_FILE:${name}> $<TARGET_FILE_DIR:${name}>/${name}.hex
    COMMAND ${CMAKE_COMMAND} -DSIZE=${AVR_SIZE} -DELF=$<TARGET_FILE:${name}>
            -DFLASH_MAX=${GAITLAB_FLASH_BUDGET} -DRAM_MAX=${GAITLAB_RAM_BUDGET}
            -DENFORCE=${GAITLAB_ENFORCE_BUDGET}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_size.cmake
    VERBATIM)
endfunction()

gaitlab_avr_image(gaitlab_bringup SOURCES bringup_main.cpp)

# The real firmware: the core's gl::Firmware on this board (only once the core provides it).
if(TARGET gaitlab_fw_core AND EXISTS ${PROJECT_SOURCE_DIR}/firmware/core/firmware.cpp)
  gaitlab_avr_image(gaitlab_fw SOURCES main.cpp LIBS gaitlab_fw_core)
endif()
