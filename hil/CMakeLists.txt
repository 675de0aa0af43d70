# Hardware in the loop: the real firmware ELF on a simavr ATmega328P board (board/), and the
# HIL test suite (tests/, ctest label `hil`) that runs against it, or against a real board when
# GAITLAB_HIL_PORT names its serial port.
# Debian's simavr.pc requires libelf.pc (libelf-dev), which only the static library needs: find
# the shared library directly instead.
find_library(SIMAVR_LIBRARY simavr REQUIRED)
find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr REQUIRED)
add_library(gaitlab_simavr INTERFACE)
target_include_directories(gaitlab_simavr SYSTEM INTERFACE ${SIMAVR_INCLUDE_DIR})
target_link_libraries(gaitlab_simavr INTERFACE ${SIMAVR_LIBRARY})
find_package(CLI11 REQUIRED)
include(ExternalProject)

# --- the firmware images, built for the AVR by a nested build of this same tree ---------------
set(GAITLAB_AVR_FW_DIR ${PROJECT_BINARY_DIR}/avr-firmware)
set(GAITLAB_AVR_FW_ELF ${GAITLAB_AVR_FW_DIR}/firmware/gaitlab_fw.elf)
set(GAITLAB_AVR_BRINGUP_ELF ${GAITLAB_AVR_FW_DIR}/firmware/gaitlab_bringup.elf)
find_program(GAITLAB_AVR_SIZE_TOOL avr-size)
# For bench/avr (configured after this directory).
set(GAITLAB_AVR_FW_ELF ${GAITLAB_AVR_FW_ELF} PARENT_SCOPE)
set(GAITLAB_AVR_BRINGUP_ELF ${GAITLAB_AVR_BRINGUP_ELF} PARENT_SCOPE)
ExternalProject_Add(gaitlab_avr_firmware
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${GAITLAB_AVR_FW_DIR}
  CMAKE_GENERATOR Ninja
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/toolchains/avr-gcc.cmake
             -DGAITLAB_TARGET=avr -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGAITLAB_ENFORCE_BUDGET=OFF
             -DGAITLAB_WERROR=${GAITLAB_WERROR}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${GAITLAB_AVR_BRINGUP_ELF} ${GAITLAB_AVR_FW_ELF}
  USES_TERMINAL_BUILD ON)

# --- the simulated board -------------------------------------------------------------------------
add_library(gaitlab_hil_board STATIC
  board/ina219_twi_slave.cpp board/uart_pty_bridge.cpp board/pin_recorder.cpp
  board/servo_load_model.cpp board/sim_board.cpp
  ${PROJECT_SOURCE_DIR}/firmware/emulator/ina219_model.cpp)   # the shared INA219 register model
target_include_directories(gaitlab_hil_board PUBLIC board ${PROJECT_SOURCE_DIR}/firmware/emulator)
target_link_libraries(gaitlab_hil_board PUBLIC gaitlab_simavr gaitlab_flash util)

add_executable(gaitlab-hil-board board/main.cpp)
target_link_libraries(gaitlab-hil-board PRIVATE gaitlab_hil_board CLI11::CLI11)
set_target_properties(gaitlab-hil-board PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(gaitlab-hil-board gaitlab_avr_firmware)

# --- the HIL suite ---------------------------------------------------------------------------------
file(GLOB hil_test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
add_executable(test_hil ${hil_test_srcs} ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp)
# The suite talks to the board through the host's own link code, and predicts the pulse trains
# with the firmware core built for the host.
target_link_libraries(test_hil PRIVATE doctest::doctest gaitlab_link gaitlab_fw_core gaitlab_hil_board gaitlab_flash)
# Raw frames with chosen seqs, as the emulator's conformance tests build them.
target_include_directories(test_hil PRIVATE ${PROJECT_SOURCE_DIR}/tests/protocol)
target_compile_definitions(test_hil PRIVATE
  GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GAITLAB_BINARY_DIR="${PROJECT_BINARY_DIR}"
  GAITLAB_HIL_BOARD_EXE="$<TARGET_FILE:gaitlab-hil-board>"
  GAITLAB_AVR_FW_ELF="${GAITLAB_AVR_FW_ELF}"
  GAITLAB_AVR_BRINGUP_ELF="${GAITLAB_AVR_BRINGUP_ELF}"
  # The real Arduino bootloaders (Debian's arduino-core-avr); the tests that need one skip
  # without it.
  GAITLAB_ARDUINO_BOOTLOADERS="/usr/share/arduino/hardware/arduino/avr/bootloaders")
add_dependencies(test_hil gaitlab-hil-board gaitlab_avr_firmware)
# `gaitlab flash` is tested end to end when the CLI is part of this build.
if(TARGET gaitlab)
  target_compile_definitions(test_hil PRIVATE GAITLAB_CLI_EXE="$<TARGET_FILE:gaitlab>")
  add_dependencies(test_hil gaitlab)
endif()
include(doctest)
doctest_discover_tests(test_hil TEST_PREFIX "hil: " PROPERTIES LABELS hil RUN_SERIAL TRUE)

# The flash and RAM budget of the firmware image (the `avr` preset fails its build over budget;
# the nested build above only warns, so that the suite still runs an image that grew): the same
# check as a test, so CI fails when the image no longer fits.
include(${PROJECT_SOURCE_DIR}/firmware/targets/atmega328p/budget.cmake)
add_test(NAME "hil: the firmware image fits its flash and RAM budget"
  COMMAND ${CMAKE_COMMAND} -DSIZE=${GAITLAB_AVR_SIZE_TOOL} -DELF=${GAITLAB_AVR_FW_ELF}
          -DFLASH_MAX=${GAITLAB_FLASH_BUDGET} -DRAM_MAX=${GAITLAB_RAM_BUDGET} -DENFORCE=ON
          -P ${PROJECT_SOURCE_DIR}/firmware/targets/atmega328p/check_size.cmake)
set_tests_properties("hil: the firmware image fits its flash and RAM budget" PROPERTIES LABELS hil)
