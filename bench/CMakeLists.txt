# Benchmarks print figures (they assert nothing). One directory per area: bench/<area>/.
file(GLOB areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(a ${areas})
  get_filename_component(an ${a} NAME)
  if(IS_DIRECTORY ${a} AND EXISTS ${a}/CMakeLists.txt AND NOT an IN_LIST GAITLAB_SKIP)
    add_subdirectory(${a})
  endif()
endforeach()
