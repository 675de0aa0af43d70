# gaitlab_warnings: the warning flags of the whole tree, in one INTERFACE target that every library
# and program links (gaitlab_link_warnings() below does the linking, at the end of the top-level
# CMakeLists.txt): the host code, the tests, benches and fuzz targets, the HIL board, and the
# firmware built by avr-gcc 5.4 (the `avr` preset, and the nested AVR build of hil/).
#
# Each flag below is met by the tree as it is. Left out, with what they would flag here (host
# build, GCC 12; AVR build, avr-gcc 5.4):
#  -Wsign-conversion   every std::array / std::vector indexed with an int
#  -Wconversion        on the host: size_t and uint64_t turned into double for averages and
#                      rates; it is on for the firmware world (see GAITLAB_FIRMWARE_WORLD below)
#  -Wdouble-promotion  float maths of the host-only firmware functions and the twin; on the AVR
#                      a double is a float
#  -Wold-style-cast    the AVR target layer's register code ((uint8_t)~mask) and avr-libc macros
#  -Wuseless-cast      casts that are no-ops only where int is 16 bits (the AVR)
#  -Wnull-dereference  false alarms inside libstdc++ and Boost.Asio after inlining
# Third-party headers do not count: they are included as system headers (imported targets such
# as OpenCV's, Debian's /usr/include, and SYSTEM for the ones found by path: simavr, MuJoCo).
option(GAITLAB_WERROR "turn every compiler warning into an error (CI turns it on)" OFF)

add_library(gaitlab_warnings INTERFACE)
set(_gl_cxx "$<COMPILE_LANGUAGE:CXX>")
set(_gl_gcc "$<CXX_COMPILER_ID:GNU>")
# avr-gcc is 5.4: flags newer than that only from the GCC that has them.
set(_gl_gcc7 "$<AND:${_gl_gcc},$<VERSION_GREATER_EQUAL:$<CXX_COMPILER_VERSION>,7>>")
set(_gl_gcc8_or_clang "$<OR:$<CXX_COMPILER_ID:Clang>,$<AND:${_gl_gcc},$<VERSION_GREATER_EQUAL:$<CXX_COMPILER_VERSION>,8>>>")
target_compile_options(gaitlab_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wcast-qual -Wformat=2 -Wundef -Wredundant-decls
  -Wmissing-declarations
  $<${_gl_cxx}:-Wnon-virtual-dtor -Woverloaded-virtual>
  $<${_gl_gcc}:-Wlogical-op>
  $<${_gl_gcc7}:-Wduplicated-cond -Wduplicated-branches -Wimplicit-fallthrough>
  $<${_gl_gcc8_or_clang}:$<${_gl_cxx}:-Wextra-semi>>
  # The firmware world (the protocol, the core, the AVR target layer and images: every target
  # that links gaitlab_fw_flags) is fixed-point code where a silent narrowing is a bug.
  $<$<BOOL:$<TARGET_PROPERTY:GAITLAB_FIRMWARE_WORLD>>:-Wconversion>
  $<$<BOOL:${GAITLAB_WERROR}>:-Werror>)

# Links gaitlab_warnings into every library and program defined in <dir> and below, and marks
# the firmware world's targets (GAITLAB_FIRMWARE_WORLD). Called once, after every directory has
# been added, so a target added anywhere in the tree gets the flags without listing it here.
function(gaitlab_link_warnings dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      target_link_libraries(${t} PRIVATE gaitlab_warnings)
      get_target_property(libs ${t} LINK_LIBRARIES)
      if(libs AND "gaitlab_fw_flags" IN_LIST libs)
        set_property(TARGET ${t} PROPERTY GAITLAB_FIRMWARE_WORLD ON)
      endif()
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(s ${subdirs})
    gaitlab_link_warnings(${s})
  endforeach()
endfunction()
