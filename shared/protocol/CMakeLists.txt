# The serial protocol shared by the firmware and the host: freestanding C++14 (also built by
# avr-g++ 5.4 for the ATmega328P), so no heap, exceptions, RTTI or STL.
add_library(gaitlab_protocol STATIC
  cobs.cpp
  crc16.cpp
  frame.cpp
  messages.cpp
  names.cpp)
target_include_directories(gaitlab_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# PRIVATE: the freestanding flags (-fno-exceptions -fno-rtti) say how this library is compiled;
# they must not leak into host code (the link, the CLI, the tests) that uses its headers.
target_link_libraries(gaitlab_protocol PRIVATE gaitlab_fw_flags)
set_target_properties(gaitlab_protocol PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON
                                                  CXX_EXTENSIONS OFF)

# On the AVR, the protocol's footprint (docs/protocol.md, section 8): the device side alone
# (avr_footprint.cpp) and the same I/O loop without it; avr-size prints both images.
if(GAITLAB_TARGET STREQUAL "avr")
  foreach(prog avr_footprint avr_footprint_baseline)
    add_executable(gaitlab_${prog} ${prog}.cpp)
    target_link_libraries(gaitlab_${prog} PRIVATE gaitlab_protocol gaitlab_fw_flags)
    set_target_properties(gaitlab_${prog} PROPERTIES SUFFIX ".elf")
    add_custom_command(TARGET gaitlab_${prog} POST_BUILD COMMAND ${AVR_SIZE} $<TARGET_FILE:gaitlab_${prog}>
                       VERBATIM)
  endforeach()
endif()
