# libFuzzer targets. Inert unless configured with -DGAITLAB_FUZZ=ON and clang (scripts/fuzz.sh
# does both, in build/fuzz). Each target is fuzz/<name>.cpp defining LLVMFuzzerTestOneInput.
option(GAITLAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(NOT GAITLAB_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "GAITLAB_FUZZ=ON needs clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} found, fuzz targets skipped")
  return()
endif()

set(GAITLAB_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                       -fno-omit-frame-pointer -g)
# The libraries under test get coverage instrumentation and sanitizers too (without libFuzzer's
# main), or the fuzzer would be blind inside them.
set(GAITLAB_FUZZ_LIB_FLAGS -fsanitize=fuzzer-no-link,address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# gaitlab_add_fuzzer(<name> LIBS <in-tree libs...>): builds fuzz/<name>.cpp. List every in-tree
# library whose code should be instrumented (dependencies are not walked).
function(gaitlab_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_compile_options(${name} PRIVATE ${GAITLAB_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${GAITLAB_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  foreach(lib ${F_LIBS})
    if(TARGET ${lib})
      get_target_property(kind ${lib} TYPE)
      if(kind STREQUAL "STATIC_LIBRARY" OR kind STREQUAL "OBJECT_LIBRARY")
        target_compile_options(${lib} PRIVATE ${GAITLAB_FUZZ_LIB_FLAGS})
      endif()
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY GAITLAB_FUZZ_TARGETS ${name})
endfunction()

# Seeds for the corpora: one file per valid message (encoded frame, and the raw frame). It
# compiles the protocol sources itself: gaitlab_protocol is instrumented for libFuzzer here and
# would not link into an ordinary program.
file(GLOB protocol_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shared/protocol/*.cpp)
add_executable(fuzz_corpus_gen corpus_gen.cpp ${protocol_sources})
target_include_directories(fuzz_corpus_gen PRIVATE ${PROJECT_SOURCE_DIR}/shared
                                                   ${PROJECT_SOURCE_DIR}/tests/protocol)

# ---- Fuzz targets: one line each ----
gaitlab_add_fuzzer(fuzz_frame_parser LIBS gaitlab_protocol)
gaitlab_add_fuzzer(fuzz_firmware LIBS gaitlab_fw_core gaitlab_protocol)

# scripts/fuzz.sh reads the list of targets from here.
get_property(targets GLOBAL PROPERTY GAITLAB_FUZZ_TARGETS)
string(REPLACE ";" "\n" targets_lines "${targets}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets.txt "${targets_lines}\n")
