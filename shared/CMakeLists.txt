# Code used by both the firmware and the host: the serial protocol.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/CMakeLists.txt)
  add_subdirectory(protocol)
endif()
