# One doctest executable per area: tests/<area>/*.cpp. Each area's CMakeLists.txt calls
# gaitlab_add_suite(<area> [SERIAL] LIBS <libs...> [LABELS <labels...>]). SERIAL: ctest runs the
# suite's tests one at a time with nothing beside them (tests that wait on the wall clock, which a
# second test beside them on a 2-core machine can starve).
include(doctest)
add_library(gaitlab_doctest_main STATIC doctest_main.cpp)
target_link_libraries(gaitlab_doctest_main PUBLIC doctest::doctest)

function(gaitlab_add_suite area)
  cmake_parse_arguments(S "SERIAL" "" "LIBS;LABELS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  # doctest_discover_tests splits a test name at ';' (a CMake list separator): the pieces match
  # no test case, and ctest reports a pass for a test that never ran.
  foreach(src ${srcs})
    file(STRINGS ${src} bad REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${src}: a TEST_CASE name contains ';', which ctest would never run: ${bad}")
    endif()
  endforeach()
  set(exe test_${area})
  add_executable(${exe} ${srcs})
  target_link_libraries(${exe} PRIVATE gaitlab_doctest_main ${S_LIBS})
  target_compile_definitions(${exe} PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            GAITLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(labels ${area} ${S_LABELS})
  set(serial FALSE)
  if(S_SERIAL)
    set(serial TRUE)
  endif()
  doctest_discover_tests(${exe} TEST_PREFIX "${area}: " PROPERTIES LABELS "${labels}" RUN_SERIAL ${serial})
endfunction()

file(GLOB areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(a ${areas})
  get_filename_component(an ${a} NAME)
  if(IS_DIRECTORY ${a} AND EXISTS ${a}/CMakeLists.txt AND NOT an IN_LIST GAITLAB_SKIP)
    add_subdirectory(${a})
  endif()
endforeach()
