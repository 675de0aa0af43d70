# What `gaitlab flash` needs besides the CLI: the Intel HEX reader, the board table, and
# avrdude run under time limits with its output interpreted. The HIL board loads the real
# bootloaders with the same HEX reader.
add_library(gaitlab_flash STATIC intel_hex.cpp boards.cpp avrdude_log.cpp avrdude_run.cpp)
target_include_directories(gaitlab_flash PUBLIC ${PROJECT_SOURCE_DIR}/host)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_flash CACHE INTERNAL "")
