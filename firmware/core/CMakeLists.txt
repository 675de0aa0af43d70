# The platform-free firmware core: motion (scheduler, foot path, IK, servo map), sensing
# (INA219, energy) and the command handler. Freestanding C++14: it is also built for the
# ATmega328P, so every file here sticks to <stdint.h>/<math.h>/<string.h>; what the firmware
# links is integer-only (the float functions are the host's and never reach the AVR image).
# The glob lets new core files join without editing this list.
file(GLOB GAITLAB_FW_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gaitlab_fw_core STATIC ${GAITLAB_FW_CORE_SOURCES} ${CORE_EXTRA_SOURCES})
target_include_directories(gaitlab_fw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_target_properties(gaitlab_fw_core PROPERTIES
  CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS ON)
# PIC only on the host (the emulator's shared pieces link it); avr-gcc has no PIC.
if(NOT GAITLAB_TARGET STREQUAL "avr")
  set_target_properties(gaitlab_fw_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
# PRIVATE (like gaitlab_protocol): the freestanding flags (-fno-exceptions -fno-rtti) say how
# this library is compiled; they must not leak into the host code and tests that use it.
target_link_libraries(gaitlab_fw_core PRIVATE gaitlab_fw_flags)
# shared/protocol is written in parallel; link it as soon as its target exists.
if(TARGET gaitlab_protocol)
  target_link_libraries(gaitlab_fw_core PUBLIC gaitlab_protocol)
endif()
target_link_libraries(gaitlab_fw_core PUBLIC m)
