cmake_minimum_required(VERSION 3.25)
project(gaitlab VERSION 0.1.0 LANGUAGES C CXX)

# Two worlds share this tree:
#  - the freestanding firmware world (firmware/core, shared/protocol): C++14, no heap, no
#    exceptions, no RTTI, only <stdint.h>/<math.h>/<string.h>; it must also build with avr-gcc 5.4.
#  - the host world (emulator, host programs, tests): C++20 with Debian's libraries.
# GAITLAB_TARGET selects what is built: "host" (default) or "avr" (see toolchains/avr-gcc.cmake).
set(GAITLAB_TARGET "host" CACHE STRING "host or avr")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Areas (directory names such as vision, twin, hil) to leave out, e.g. while one is being built.
set(GAITLAB_SKIP "" CACHE STRING "semicolon-separated area directories to skip")

# Flags that make the firmware world freestanding-clean on every compiler.
add_library(gaitlab_fw_flags INTERFACE)
target_compile_options(gaitlab_fw_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)

# The warning flags of every target (cmake/warnings.cmake; GAITLAB_WERROR=ON makes them errors).
include(cmake/warnings.cmake)
add_subdirectory(shared)
add_subdirectory(firmware)

if(GAITLAB_TARGET STREQUAL "host")
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  enable_testing()
  find_package(doctest REQUIRED)
  foreach(dir host hil bench fuzz tests)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST GAITLAB_SKIP)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

# Last, once every target exists: each one links gaitlab_warnings.
gaitlab_link_warnings(${CMAKE_CURRENT_SOURCE_DIR})
