# The host firmware emulator: the real firmware core on host HAL implementations.
#  gaitlab_emu  library (C++20): EmulatedBoard and its parts, embeddable in-process.
#  gaitlab-emu  program: the board on a pseudo-terminal, in realtime or caller-stepped time.
find_package(CLI11 REQUIRED)

add_library(gaitlab_emu STATIC
  byte_faults.h
  byte_transport.h
  emulated_board.cpp
  emulator_options.cpp
  file_storage.cpp
  firmware_instance.h
  ina219_model.cpp
  memory_transport.cpp
  pseudo_terminal.cpp
  pty_uart.cpp
  real_firmware.cpp
  sim_clock.cpp
  sim_i2c.cpp
  sim_ina219.cpp
  sim_servos.cpp
  sim_system.cpp)
target_compile_features(gaitlab_emu PUBLIC cxx_std_20)
target_include_directories(gaitlab_emu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/firmware)
set_target_properties(gaitlab_emu PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The core is linked for its code and headers only: its usage requirements carry the
# freestanding flags (-fno-exceptions -fno-rtti), which are wrong for this host library.
target_link_libraries(gaitlab_emu PUBLIC gaitlab_fw_core)
target_include_directories(gaitlab_emu PUBLIC $<TARGET_PROPERTY:gaitlab_fw_core,INTERFACE_INCLUDE_DIRECTORIES>)
if(TARGET gaitlab_protocol)
  target_link_libraries(gaitlab_emu PUBLIC $<LINK_ONLY:gaitlab_protocol>)
  target_include_directories(gaitlab_emu PUBLIC $<TARGET_PROPERTY:gaitlab_protocol,INTERFACE_INCLUDE_DIRECTORIES>)
endif()

add_executable(gaitlab-emu main.cpp)
target_link_libraries(gaitlab-emu PRIVATE gaitlab_emu CLI11::CLI11)
set_target_properties(gaitlab-emu PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Figures: stepped speed, realtime tick jitter, pty round-trip latency.
add_executable(gaitlab-emu-bench emu_bench.cpp)
target_link_libraries(gaitlab-emu-bench PRIVATE gaitlab_emu)
set_target_properties(gaitlab-emu-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
