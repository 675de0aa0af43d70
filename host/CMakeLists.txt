# Host programs. Each area is a library; the `gaitlab` CLI (host/cli) links all of them.
# Libraries register their names in GAITLAB_HOST_LIBS so the CLI picks them up.
set(GAITLAB_HOST_LIBS "" CACHE INTERNAL "")
foreach(dir link flash vision config trainer twin simworld report rig session cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST GAITLAB_SKIP)
    add_subdirectory(${dir})
  endif()
endforeach()
